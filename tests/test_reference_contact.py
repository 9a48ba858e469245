"""The independent collision reference (postproc/base/reference_contact.py) against closed forms, no YADE."""
import dataclasses
import math

from postproc.base import reference_contact


def _stick_closed_form_et(material, mass, radius):
    """et of two equal free disks whose tangential spring-dashpot never slides.

    The tangential contact is an oscillator of reduced mass m_t = 1 / (2/m + 2 r^2/I),
    I = m r^2 / 2 (m/6: rotation included), started at zero spring with v_t = v0, and
    released after the normal contact time pi / omega_d (m/2, unclamped: overlap zero).
    """
    m_n = 0.5 * mass
    m_t = 1.0 / (2.0 / mass + 2.0 * radius ** 2 / (0.5 * mass * radius ** 2))
    t_c = math.pi / math.sqrt(material.kn / m_n - (material.eta_n / (2 * m_n)) ** 2)
    root = math.sqrt(material.eta_t ** 2 - 4 * m_t * material.kt)  # overdamped at the paper's values
    s1, s2 = (-material.eta_t + root) / (2 * m_t), (-material.eta_t - root) / (2 * m_t)
    return -(s1 * math.exp(s1 * t_c) - s2 * math.exp(s2 * t_c)) / (s1 - s2)


def test_sticking_oblique_collision_is_the_tangential_oscillator(material, checks_config):
    """Paper model, cap out of reach: et is the closed form, +0.0068.

    Tolerance 1e-4 absolute: the closed form ignores the overlap (centre distance
    2r - overlap, peak 0.007 d), which moves et by -4.8e-5 at vn = 0.01 and -3.7e-6
    at vn = 0.001 (measured); the step's error is below 1e-6 (dt 2e-4 vs 1e-4).
    The spring preload the reference used to carry out of its zero-overlap first
    step (eta_t vt) moved et to -0.026.
    """
    col = checks_config["collision"]
    mass = material.disk_mass(material.diameter_small)
    r = 0.5 * material.diameter_small
    model = dataclasses.replace(reference_contact.paper_model(material), mu=col["stick_mu"])
    en, et = reference_contact.collide(model, mass, mass, r, r, -col["approach_speed"], col["tangential_speed"],
                                       col["reference_dt"])
    expected = _stick_closed_form_et(material, mass, r)
    assert abs(expected - 0.0068) < 1e-4, expected
    assert abs(et - expected) <= 1e-4, (et, expected)
    assert abs(en - reference_contact.unclamped_normal_restitution(material.kn, material.eta_n, 0.5 * mass)) <= 1e-3 * en

