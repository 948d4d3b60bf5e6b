"""The key reference of the case file (docs/case-file.md), written from its JSON Schema.

``python -m trainbridge.io.case_reference > docs/case-file.md`` regenerates
the page; a test keeps the file and :func:`key_reference` equal.
"""

from __future__ import annotations

from .schema import TABLES, case_json_schema

HEADER = """\
# Case file keys

The tables and keys of a case file (TOML), with their units, ranges, choices
and defaults. This page is generated from the case file's schema
(`python -m trainbridge.io.case_reference > docs/case-file.md`); do not edit
it by hand. Speeds are in km/h, everything else in SI units as given in the
*unit* column. Unknown tables and keys are refused by name; every error names
the key as written here (`bridge.span`, `fatigue.traffic[0].per_day`).

`[bridge]` is always needed. `trainbridge run` needs `[bridge] damping`,
`[train]` and `[speeds]`; `trainbridge check` may omit all three (the check
chooses them by EN 1991-2); `trainbridge fatigue` needs `[bridge] damping` and
`[fatigue]`, takes `[train]` only for `model` and no `[speeds]`.
"""

BRIDGE_INTRO = ('`type` chooses the bridge type (default `"simply-supported"`); each type '
                "takes its own keys.")


def _resolve(schema: dict, node: dict) -> dict:
    ref = node.get("$ref")
    if ref:
        return schema["$defs"][ref.rsplit("/", 1)[1]]
    return node


def _unwrap(node: dict) -> dict:
    """A key's schema without the ``null`` of an optional key (description and unit kept)."""
    options = [o for o in node.get("anyOf", ()) if o.get("type") != "null"]
    if "anyOf" in node and len(options) == 1:
        inner = dict(options[0])
        for k in ("description", "unit"):
            if k in node:
                inner.setdefault(k, node[k])
        return inner
    return node


def _kind(schema: dict, node: dict) -> str:
    """The value's form in words: number, integer, list of numbers, one of "a", "b"..."""
    node = _unwrap(node)
    if "const" in node:
        return f'`"{node["const"]}"`'
    if "enum" in node:
        return "one of " + ", ".join(f'`"{v}"`' for v in node["enum"])
    if "anyOf" in node:
        opts = node["anyOf"]
        if (len(opts) == 2 and opts[1].get("type") == "array"
                and opts[1].get("items") == opts[0] and "maxItems" not in opts[1]):
            return f"{_kind(schema, opts[0])}, or a list of them"
        return " or ".join(dict.fromkeys(_kind(schema, o) for o in opts))
    if "$ref" in node:
        return "table"
    t = node.get("type")
    if t == "array":
        items = _resolve(schema, node.get("items", {}))
        if items.get("type") == "object":
            return "list of tables"
        n = node.get("maxItems")
        size = f"{n} " if n is not None and n == node.get("minItems") else ""
        return f"list of {size}" + _plural(_kind(schema, items))
    if t == "number":
        return "number" + _range(node)
    if t == "integer":
        return "integer" + _range(node)
    return {"string": "string", "boolean": "true or false"}.get(t, t or "value")


def _plural(kind: str) -> str:
    for one, many in (("number", "numbers"), ("integer", "integers"), ("string", "strings")):
        if kind.startswith(one):
            return many + kind[len(one):]
    return kind


def _range(node: dict) -> str:
    parts = []
    for key, op in (("exclusiveMinimum", ">"), ("minimum", ">="), ("exclusiveMaximum", "<"),
                    ("maximum", "<=")):
        if key in node:
            parts.append(f"{op} {node[key]:g}")
    return f" ({', '.join(parts)})" if parts else ""


def _unit(node: dict) -> str:
    node = _unwrap(node)
    if "unit" in node:
        return node["unit"]
    for o in node.get("anyOf", ()):
        if "unit" in o:
            return o["unit"]
    items = node.get("items", {})
    return items.get("unit", "")


def _default(node: dict, required: bool) -> str:
    if required:
        return "required"
    if node.get("default") is None:
        return ""
    d = node["default"]
    return f'`"{d}"`' if isinstance(d, str) else f"`{str(d).lower() if isinstance(d, bool) else d}`"


def _cell(text: str) -> str:
    return text.replace("``", "`").replace("|", "\\|").replace("\n", " ")


def _table(schema: dict, title: str, model: dict, skip=()) -> list[str]:
    lines = [title, ""]
    desc = model.get("description", "")
    if desc:
        lines += [_cell(desc.strip()), ""]
    lines += ["| key | value | unit | default | meaning |", "|---|---|---|---|---|"]
    required = set(model.get("required", ()))
    nested = []
    for key, node in model["properties"].items():
        if key in skip:
            continue
        inner = _unwrap(node)
        target = _resolve(schema, inner)
        if target.get("type") == "object" and "$ref" in inner:
            nested.append((key, target))
            continue
        items = _resolve(schema, inner.get("items", {})) if inner.get("type") == "array" else {}
        if items.get("type") == "object":
            nested.append((f"{key}[i]", items))
        description = inner.get("description") or node.get("description") or ""
        lines.append(f"| `{key}` | {_cell(_kind(schema, node))} | {_cell(_unit(node))} | "
                     f"{_default(node, key in required)} | {_cell(description)} |")
    lines.append("")
    return lines, nested


def key_reference() -> str:
    """The Markdown key reference of every table of the case file."""
    schema = case_json_schema()
    out = [HEADER]
    for name, what in TABLES.items():
        node = _unwrap(schema["properties"][name])
        if name == "bridge":
            out += [f"## [bridge]: {what}", "", BRIDGE_INTRO, ""]
            for ref in node["oneOf"]:
                model = _resolve(schema, ref)
                kind = model["properties"]["type"]
                kind = kind.get("const") or _unwrap(kind).get("const") or kind.get("default")
                lines, _ = _table(schema, f'### type = "{kind}"', model, skip=("type",))
                out += lines
            continue
        model = _resolve(schema, node)
        lines, nested = _table(schema, f"## [{name}]: {what}", model)
        out += lines
        for key, sub in nested:
            sub_lines, _ = _table(schema, f"### [{name}.{key}]", sub)
            out += sub_lines
    return "\n".join(out).rstrip() + "\n"


if __name__ == "__main__":
    print(key_reference(), end="")
