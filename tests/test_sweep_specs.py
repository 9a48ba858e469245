"""The sweep tables from their specs (materials/sweep_specs.py, materials/sweeps/specs.toml). YADE-free."""
import textwrap

import pytest

from materials import params, sweep_specs
from yade_scripts.lib.sweeps import tables

SPECS = sweep_specs.load()


def committed_tables():
    return sorted(params.SWEEPS.glob("*.table"))


@pytest.mark.parametrize("name", sorted(SPECS["sections"]))
def test_every_generated_table_is_its_spec_byte_for_byte(name):
    # a hand edit of a generated table would be overwritten by the next make tables
    table = params.SWEEPS / f"{name}.table"
    text = sweep_specs.generate(SPECS, name)
    if text is None:
        assert table.is_file(), f"{name}: hand written, but there is no such table"
    else:
        assert table.read_bytes() == text.encode("utf-8"), f"{table}: not its spec's text: run make tables"


def test_every_committed_table_has_a_section():
    assert {t.stem for t in committed_tables()} == set(SPECS["sections"])


def test_the_table_whose_runs_are_under_way_stays_hand_written():
    # its lines are addressed by number by runs in progress: no generator may rewrite it
    assert sweep_specs.form(SPECS, "accuracy_dt_slowest") == "hand_written"


def test_the_known_columns_are_the_parsers():
    assert set(sweep_specs.KNOWN_COLUMNS) == set(tables.REQUIRED + tables.OPTIONAL)
    assert len(sweep_specs.KNOWN_COLUMNS) == len(tables.REQUIRED + tables.OPTIONAL)


def write_spec(tmp_path, text):
    spec = tmp_path / "specs.toml"
    spec.write_text(textwrap.dedent(text))
    return spec


def generated(tmp_path, text, name="t"):
    spec = write_spec(tmp_path, text)
    return sweep_specs.generate(sweep_specs.load(spec), name)


GRID = '''
    columns = ["preset", "log_rate", "seed", "gamma_max"]
    [t]
    comment = """
    A grid.
    Two comment lines."""
    fixed = {preset = "demo", gamma_max = 5}
    [[t.grid]]
    log_rate = [-3.0, -2.5]
    seed = [0, 1]
    [[t.grid]]
    comment = "the second block"
    log_rate = -3.5
    seed = [10]
    gamma_max = 2
'''


def test_a_grid_nests_its_loops_in_the_order_written_and_aligns_the_columns(tmp_path):
    assert generated(tmp_path, GRID) == (
        "# A grid.\n"
        "# Two comment lines.\n"
        "preset  log_rate  seed  gamma_max\n"
        "demo    -3.0      0     5\n"
        "demo    -3.0      1     5\n"
        "demo    -2.5      0     5\n"
        "demo    -2.5      1     5\n"
        "# the second block\n"
        "demo    -3.5      10    2\n")


def test_a_generated_table_parses_to_its_grid(tmp_path):
    table = tmp_path / "t.table"
    table.write_text(generated(tmp_path, GRID))
    lines = tables.parse_table(table)
    assert [(l.lineno, l.log_rate, l.seed, l.gamma_max) for l in lines] == [
        (4, -3.0, 0, 5), (5, -3.0, 1, 5), (6, -2.5, 0, 5), (7, -2.5, 1, 5), (9, -3.5, 10, 2)]


def test_a_loop_of_inline_tables_sets_several_columns_and_wins_over_the_block(tmp_path):
    text = generated(tmp_path, '''
        [t]
        comment = "arms"
        columns = ["preset", "log_rate", "seed", "gamma_max", "start"]
        fixed = {log_rate = -2.5, gamma_max = 1, start = "rigid_clusters"}
        [[t.grid]]
        preset = "demo"
        arm = [{start = "affine"}, {preset = "demo_isolated", gamma_max = 2}]
        seed = [0]
    ''')
    assert text.splitlines()[2:] == ["demo           -2.5      0     1          affine",
                                     "demo_isolated  -2.5      0     2          rigid_clusters"]


def test_ditto_columns_are_written_as_equals_where_they_repeat(tmp_path):
    text = generated(tmp_path, '''
        [t]
        comment = "ditto"
        columns = ["preset", "log_rate", "seed", "gamma_max", "time", "mem"]
        fixed = {preset = "paper", gamma_max = 10, mem = "4G"}
        ditto = ["time", "mem"]
        [[t.grid]]
        cell = [{log_rate = -5.0, time = "7-00:00:00"}, {log_rate = -4.5, time = "1:00:00"}]
        seed = [0, 1]
    ''')
    assert [line.split()[-2:] for line in text.splitlines()[2:]] == [
        ["7-00:00:00", "4G"], ["=", "="], ["1:00:00", "="], ["=", "="]]


TWIN = GRID + '''
    [u]
    comment = "the twin"
    from = "t"
    set = {gamma_max = 8}
    [u.map.preset]
    demo = "lite"
'''


def test_a_twin_is_its_base_with_columns_set_and_values_mapped(tmp_path):
    assert generated(tmp_path, TWIN, "u") == (
        "# the twin\n"
        "preset  log_rate  seed  gamma_max\n"
        "lite    -3.0      0     8\n"
        "lite    -3.0      1     8\n"
        "lite    -2.5      0     8\n"
        "lite    -2.5      1     8\n"
        "# the second block\n"
        "lite    -3.5      10    8\n")


def spec(text):
    return textwrap.dedent(text)


BASE = spec('''
    columns = ["preset", "log_rate", "seed", "gamma_max"]
    [t]
    comment = "x"
    fixed = {preset = "demo", log_rate = -2.5, gamma_max = 1}
    [[t.grid]]
    seed = [0]
''')
BAD_SPECS = [
    (spec('''
        [t]
        comment = "x"
        columns = ["preset", "log_rate", "seed", "gamma_max", "colour"]
        [[t.grid]]
        seed = [0]
     '''), "key 't.columns' names unknown column 'colour' (known: preset, log_rate, "),
    (BASE.replace(", gamma_max = 1", ""), "key 't.grid[1]' leaves column 'gamma_max' unset"),
    (BASE + "[[t.grid]]\nseed = []\n", "key 't.grid[2].seed' is an empty loop"),
    (BASE.replace("gamma_max = 1", "gamma_max = true"), "key 't.fixed.gamma_max' = True is not a number or a string"),
    (BASE.replace("seed = [0]", "seed = [0, \"1 2\"]"), "key 't.grid[1].seed[2]' = '1 2' must be a non-empty cell"),
    (BASE.replace("seed = [0]", "seed = [0]\nrate = [{seed = 1}]"),
     "key 't.grid[1].rate' sets column 'seed', which another loop of the block sets too"),
    (BASE.replace("seed = [0]", "seeds = [0]"), "key 't.grid[1].seeds' is not a column of the table"),
    (BASE.replace('comment = "x"', 'comment = "x"\nfrom = "t"'),
     "section '[t]' needs exactly one of the keys grid, from, hand_written (has grid, from)"),
    (BASE.replace('comment = "x"', 'comment = "x"\nseeds = [0]'),
     "unknown key 't.seeds' (allowed with grid: comment, columns, fixed, ditto, grid)"),
    (BASE + '[u]\ncomment = "y"\nfrom = "v"\n[v]\ncomment = "z"\nfrom = "u"\n',
     "key 'v.from' = 'u' comes back to itself (u -> v -> u)"),
    (BASE + '[u]\nhand_written = "runs under way"\n[v]\ncomment = "y"\nfrom = "u"\n',
     "key 'v.from' = 'u' must name a generated table of the file"),
    (BASE + '[u]\ncomment = "y"\nfrom = "t"\n[u.map.preset]\nlite = "paper"\n',
     "key 'u.map.preset.lite': table t has no line with preset = lite"),
    (BASE + '[u]\ncomment = "y"\nfrom = "t"\nset = {preset = "lite"}\n[u.map.preset]\ndemo = "paper"\n',
     "key 'u.map.preset': the column is in 'u.set' too"),
    (BASE + '[u]\nfrom = "t"\n', "key 'u.comment' must be a non-empty string"),
]


@pytest.mark.parametrize("text, message", BAD_SPECS, ids=[m.split("'")[1] for _, m in BAD_SPECS])
def test_a_bad_spec_raises_one_line_naming_the_file_and_the_key(tmp_path, text, message):
    path = tmp_path / "specs.toml"
    path.write_text(text)
    with pytest.raises(sweep_specs.SpecError) as error:
        specs = sweep_specs.load(path)
        for name in specs["sections"]:
            sweep_specs.generate(specs, name)
    assert str(error.value).startswith(f"{path}: {message}")
    assert "\n" not in str(error.value)


def test_the_command_checks_writes_and_names_each_table_that_differs(tmp_path, capsys):
    spec = write_spec(tmp_path, TWIN)
    assert sweep_specs.main(["--spec", str(spec)]) == 0
    assert sorted(p.name for p in tmp_path.glob("*.table")) == ["t.table", "u.table"]
    assert sweep_specs.main(["--check", "--spec", str(spec)]) == 0
    (tmp_path / "u.table").write_text((tmp_path / "u.table").read_text().replace("lite    -3.5", "lite    -4.5"))
    (tmp_path / "stray.table").write_text("preset log_rate seed gamma_max\ndemo -2.5 0 1\n")
    capsys.readouterr()
    assert sweep_specs.main(["--check", "--spec", str(spec)]) == 1
    errors = capsys.readouterr().err.splitlines()
    assert len(errors) == 2
    assert errors[0].endswith("stray.table: no section [stray] in " + sweep_specs.shown(spec))
    assert errors[1].endswith("u.table: differs from its spec [u] in " + sweep_specs.shown(spec) + " (make tables)")
    (tmp_path / "stray.table").unlink()
    assert sweep_specs.main(["--spec", str(spec)]) == 0
    assert sweep_specs.main(["--check", "--spec", str(spec)]) == 0


def test_the_command_says_a_bad_spec_in_one_line_and_writes_nothing(tmp_path, capsys):
    spec = write_spec(tmp_path, GRID + '\n[u]\ncomment = "y"\nfrom = "nowhere"\n')
    assert sweep_specs.main(["--spec", str(spec)]) == 2
    assert capsys.readouterr().err == f"{spec}: key 'u.from' = 'nowhere' must name a generated table of the file\n"
    assert not list(tmp_path.glob("*.table"))
