"""The sweep tables of materials/sweeps/ from their specs (materials/sweeps/specs.toml).

    python3 -m materials.sweep_specs            # write each generated table that differs from its spec
    python3 -m materials.sweep_specs --check    # write nothing; exit 1 naming each table that differs

One section per table <name>.table, in one of three forms (the spec file's head explains them):
a grid (nested loops over column values, in blocks), a twin (another table's lines with columns
set or renamed) or hand written (left alone). A table is written in one canonical format, so
that a spec gives exactly one text: the comment lines ("# " and a line of `comment`), the column
header, then one line per run, each block's comment line before its lines; every column but the
last padded to its longest cell plus two blanks. The runs' keys (sweeps.parse_table) are the
cells; the generator knows nothing of presets or variants, the test of every committed table
parses them. A bad spec raises SpecError: one line naming the file and the key.
"""
import argparse
import itertools
import sys
from dataclasses import dataclass
from pathlib import Path

from materials import params

# the columns yade_scripts/lib/sweeps/tables.py reads (REQUIRED + OPTIONAL; tests/test_sweep_specs.py checks they agree)
KNOWN_COLUMNS = ("preset", "log_rate", "seed", "gamma_max", "description", "dt", "variant", "start",
                 "cpus", "time", "mem", "local", "pressure", "consolidation", "consolidation_test", "material")
FORMS = ("grid", "from", "hand_written")
KEYS = {"grid": ("comment", "columns", "fixed", "ditto", "grid"),
        "from": ("comment", "from", "set", "map"),
        "hand_written": ("hand_written",)}
GAP = 2


class SpecError(params.ParameterError):
    """A sweep spec that cannot give a table."""


@dataclass
class Table:
    """A generated table's columns, those written '=' where they repeat, and its items in order:
    ("comment", text) or ("row", {column: cell})."""
    columns: list
    ditto: list
    items: list


def load(path=params.SWEEP_SPECS):
    """The spec file's sections {table name: section}, each with a known form."""
    path = Path(path)
    data = params.read_toml(path)
    sections = {k: v for k, v in data.items() if isinstance(v, dict)}
    settings = {k: v for k, v in data.items() if not isinstance(v, dict)}
    unknown = sorted(set(settings) - {"columns"})
    if unknown:
        raise SpecError(f"{path}: unknown key '{unknown[0]}' (allowed at the top: columns, then one section per table)")
    for name, section in sections.items():
        forms = [f for f in FORMS if f in section]
        if len(forms) != 1:
            raise SpecError(f"{path}: section '[{name}]' needs exactly one of the keys {', '.join(FORMS)}"
                            f" (has {', '.join(forms) or 'none'})")
        extra = sorted(set(section) - set(KEYS[forms[0]]))
        if extra:
            raise SpecError(f"{path}: unknown key '{name}.{extra[0]}' (allowed with {forms[0]}: {', '.join(KEYS[forms[0]])})")
    return {"path": path, "columns": settings.get("columns"), "sections": sections}


def form(specs, name):
    return next(f for f in FORMS if f in specs["sections"][name])


def cell(path, key, value):
    """A value's text in the table: a TOML number as Python prints it, or a string without blanks."""
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise SpecError(f"{path}: key '{key}' = {value!r} is not a number or a string")
    text = str(value)
    if not text or any(c.isspace() for c in text) or "#" in text:
        raise SpecError(f"{path}: key '{key}' = {value!r} must be a non-empty cell without blanks or '#'")
    return text


def _string(path, key, value):
    if not isinstance(value, str) or not value.strip():
        raise SpecError(f"{path}: key '{key}' must be a non-empty string")
    return value


def _columns(path, key, columns, allowed=KNOWN_COLUMNS):
    if not isinstance(columns, list) or not columns or len(set(columns)) != len(columns):
        raise SpecError(f"{path}: key '{key}' must be a non-empty list of distinct column names")
    for column in columns:
        if column not in allowed:
            raise SpecError(f"{path}: key '{key}' names unknown column {column!r} (known: {', '.join(allowed)})")
    return columns


def _assignments(path, key, table, columns):
    """{column: cell} of an inline table whose keys must be columns of the table."""
    if not isinstance(table, dict):
        raise SpecError(f"{path}: key '{key}' must be a table of column = value")
    for column in table:
        if column not in columns:
            raise SpecError(f"{path}: key '{key}.{column}' is not a column of the table ({', '.join(columns)})")
    return {column: cell(path, f"{key}.{column}", value) for column, value in table.items()}


def _loop(path, where, key, values, columns):
    """A block's loop `key` (at `where`): its list of {column: cell}, one per value."""
    if not values:
        raise SpecError(f"{path}: key '{where}' is an empty loop")
    if all(isinstance(v, dict) for v in values):
        return [_assignments(path, f"{where}[{i}]", v, columns) for i, v in enumerate(values, start=1)]
    if key not in columns:
        raise SpecError(f"{path}: key '{where}' is not a column of the table ({', '.join(columns)}); "
                        "a loop setting several columns is a list of inline tables")
    return [{key: cell(path, f"{where}[{i}]", v)} for i, v in enumerate(values, start=1)]


def _block(path, where, block, columns, fixed):
    """The items of one [[name.grid]] block: its comment, then the rows of its loops."""
    if not isinstance(block, dict):
        raise SpecError(f"{path}: key '{where}' must be a [[...grid]] block")
    items = [("comment", _string(path, f"{where}.comment", block["comment"]))] if "comment" in block else []
    scalars, loops, looped = {}, [], set()
    for key, value in block.items():
        if key == "comment":
            continue
        if not isinstance(value, list):
            if key not in columns:
                raise SpecError(f"{path}: key '{where}.{key}' is not a column of the table ({', '.join(columns)})")
            scalars[key] = cell(path, f"{where}.{key}", value)
            continue
        loop = _loop(path, f"{where}.{key}", key, value, columns)
        touched = set().union(*loop)
        if touched & looped:
            raise SpecError(f"{path}: key '{where}.{key}' sets column '{sorted(touched & looped)[0]}', "
                            "which another loop of the block sets too")
        looped |= touched
        loops.append(loop)
    for combination in itertools.product(*loops):
        row = {**fixed, **scalars}
        for assignment in combination:
            row.update(assignment)
        missing = [c for c in columns if c not in row]
        if missing:
            raise SpecError(f"{path}: key '{where}' leaves column '{missing[0]}' unset (give it in fixed, the block or a loop)")
        items.append(("row", {c: row[c] for c in columns}))
    return items


def _grid(specs, name, section):
    path = specs["path"]
    columns = _columns(path, f"{name}.columns", section.get("columns", specs["columns"]))
    ditto = _columns(path, f"{name}.ditto", section["ditto"], columns) if "ditto" in section else []
    fixed = _assignments(path, f"{name}.fixed", section.get("fixed", {}), columns)
    blocks = section["grid"]
    if not isinstance(blocks, list) or not blocks:
        raise SpecError(f"{path}: key '{name}.grid' must be one or more [[{name}.grid]] blocks")
    items = []
    for i, block in enumerate(blocks, start=1):
        items += _block(path, f"{name}.grid[{i}]", block, columns, fixed)
    return Table(columns, ditto, items)


def _twin(specs, name, section, chain):
    path, base = specs["path"], section["from"]
    if not isinstance(base, str) or base not in specs["sections"] or form(specs, base) == "hand_written":
        raise SpecError(f"{path}: key '{name}.from' = {base!r} must name a generated table of the file")
    if base in chain:
        raise SpecError(f"{path}: key '{name}.from' = {base!r} comes back to itself ({' -> '.join(chain + (name, base))})")
    table = build(specs, base, chain + (name,))
    settings = _assignments(path, f"{name}.set", section.get("set", {}), table.columns)
    mappings = section.get("map", {})
    if not isinstance(mappings, dict):
        raise SpecError(f"{path}: key '{name}.map' must be a table of column = {{old = new}}")
    renames = {}
    for column, mapping in mappings.items():
        mapping = _mapping(path, f"{name}.map.{column}", mapping, column, table.columns)
        renames[column] = {old: cell(path, f"{name}.map.{column}.{old}", new) for old, new in mapping.items()}
    both = sorted(set(settings) & set(renames))
    if both:
        raise SpecError(f"{path}: key '{name}.map.{both[0]}': the column is in '{name}.set' too")
    items, used = [], set()
    for kind, item in table.items:
        if kind == "row":
            item = dict(item)
            for column, rename in renames.items():
                if item[column] in rename:
                    used.add((column, item[column]))
                    item[column] = rename[item[column]]
            item.update(settings)
        items.append((kind, item))
    for column, rename in renames.items():
        for old in rename:
            if (column, old) not in used:
                raise SpecError(f"{path}: key '{name}.map.{column}.{old}': table {base} has no line with {column} = {old}")
    return Table(table.columns, table.ditto, items)


def _mapping(path, key, mapping, column, columns):
    if column not in columns:
        raise SpecError(f"{path}: key '{key}' is not a column of the table ({', '.join(columns)})")
    if not isinstance(mapping, dict) or not mapping:
        raise SpecError(f"{path}: key '{key}' must be a table of old = new values")
    return mapping


def build(specs, name, chain=()):
    """The Table of a generated section (its items; the comment is the section's own)."""
    section = specs["sections"][name]
    if form(specs, name) == "grid":
        return _grid(specs, name, section)
    return _twin(specs, name, section, chain)


def comment_lines(text):
    return [f"# {line}".rstrip() for line in text.rstrip("\n").split("\n")]


def render(comment, table):
    """The table's text in the canonical format."""
    rows, previous = [], None
    for kind, item in table.items:
        if kind == "row":
            cells = [("=" if c in table.ditto and previous is not None and previous[c] == item[c] else item[c])
                     for c in table.columns]
            rows.append(cells)
            previous = item
    widths = [max(len(x) for x in column) + GAP for column in zip(table.columns, *rows)]

    def line(cells):
        return "".join(c.ljust(w) for c, w in zip(cells[:-1], widths)) + cells[-1]
    out = comment_lines(comment) + [line(table.columns)]
    rows = iter(rows)
    for kind, item in table.items:
        out += comment_lines(item) if kind == "comment" else [line(next(rows))]
    return "\n".join(out) + "\n"


def generate(specs, name):
    """The text of table `name`, or None if it is hand written."""
    if form(specs, name) == "hand_written":
        _string(specs["path"], f"{name}.hand_written", specs["sections"][name]["hand_written"])
        return None
    section = specs["sections"][name]
    comment = _string(specs["path"], f"{name}.comment", section.get("comment"))
    return render(comment, build(specs, name))


def shown(path):
    """A path relative to the working directory where it lies inside (for messages)."""
    path = Path(path).resolve()
    return str(path.relative_to(Path.cwd())) if path.is_relative_to(Path.cwd()) else str(path)


def differing(specs, folder, write):
    """(message per table that differs from its spec or has none, messages of the tables written)."""
    problems, written = [], []
    for table in sorted(folder.glob("*.table")):
        if table.stem not in specs["sections"]:
            problems.append(f"{shown(table)}: no section [{table.stem}] in {shown(specs['path'])}")
    texts = {name: generate(specs, name) for name in specs["sections"]}  # every spec checked before a write
    for name, text in texts.items():
        target = folder / f"{name}.table"
        if text is None:
            if not target.is_file():
                problems.append(f"{shown(target)}: hand written in {shown(specs['path'])}, but there is no such table")
            continue
        if target.is_file() and target.read_text(encoding="utf-8") == text:
            continue
        if write:
            target.write_text(text, encoding="utf-8")
            written.append(f"wrote {shown(target)}")
        else:
            problems.append(f"{shown(target)}: differs from its spec [{name}] in {shown(specs['path'])} (make tables)")
    return problems, written


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python3 -m materials.sweep_specs", description=__doc__.split("\n")[0])
    parser.add_argument("--check", action="store_true", help="write nothing; exit 1 naming each table that differs")
    parser.add_argument("--spec", type=Path, default=params.SWEEP_SPECS, help="the spec file (its folder holds the tables)")
    args = parser.parse_args(argv)
    try:
        specs = load(args.spec)
        problems, written = differing(specs, Path(args.spec).parent, write=not args.check)
    except params.ParameterError as error:
        print(error, file=sys.stderr)
        return 2
    for message in written:
        print(message)
    for message in problems:
        print(message, file=sys.stderr)
    if not problems and not written:
        print(f"{shown(args.spec)}: every generated table is as its spec gives it")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
