#!/usr/bin/env python3
"""Validates JSON files against a JSON Schema (draft 2020-12) with python3-jsonschema.

  scripts/validate-json.py SCHEMA.json [--def NAME] [--lines] FILE...

--def NAME checks against SCHEMA's $defs/NAME instead of the whole schema; --lines reads one JSON
value per non-empty line of each FILE (e.g. the data lines of SSE events). Prints every error with
the file, the line and the JSON pointer of the offending value, and exits 1 when there is one;
exit 2 for unreadable input.
"""
import argparse
import json
import sys

import jsonschema


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("schema")
    ap.add_argument("--def", dest="definition")
    ap.add_argument("--lines", action="store_true")
    ap.add_argument("files", nargs="+")
    a = ap.parse_args()
    try:
        with open(a.schema) as f:
            schema = json.load(f)
    except (OSError, ValueError) as e:
        print(f"{a.schema}: {e}", file=sys.stderr)
        return 2
    jsonschema.Draft202012Validator.check_schema(schema)
    if a.definition:
        if a.definition not in schema.get("$defs", {}):
            print(f"{a.schema}: no $defs/{a.definition}", file=sys.stderr)
            return 2
        # The definition with the whole schema's $defs in reach of its references.
        schema = {"$schema": schema["$schema"], "$defs": schema["$defs"],
                  "$ref": "#/$defs/" + a.definition}
    validator = jsonschema.Draft202012Validator(schema)
    errors = checked = 0
    for path in a.files:
        try:
            with open(path) as f:
                text = f.read()
            values = []
            if a.lines:
                for n, line in enumerate(text.splitlines(), 1):
                    if line.strip():
                        values.append((f"{path}:{n}", json.loads(line)))
            else:
                values.append((path, json.loads(text)))
        except (OSError, ValueError) as e:
            print(f"{path}: {e}", file=sys.stderr)
            return 2
        if not values:
            print(f"{path}: no JSON value to check", file=sys.stderr)
            return 2
        for where, value in values:
            checked += 1
            for e in sorted(validator.iter_errors(value), key=lambda e: list(e.absolute_path)):
                pointer = "".join(f"/{p}" for p in e.absolute_path)
                print(f"{where}: {pointer or '/'}: {e.message}")
                errors += 1
    print(f"validate-json: {checked} value(s), {errors} error(s) against {a.schema}"
          + (f" $defs/{a.definition}" if a.definition else ""))
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
