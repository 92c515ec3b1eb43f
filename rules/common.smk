# Shared helpers of the workflow: case table, sediment sets and sweeps, source hashes.
# Everything here runs at parse time, so a bad configuration fails before any job starts.
import hashlib
import json
from pathlib import Path

import yaml

from fluid_stage.config_file import yaml_load   # 1e-5 a number, as the stages read it


class ConfigError(ValueError):
    pass


def deep_merge(base, over):
    """Recursive dict merge (over wins); lists and scalars are replaced."""
    out = dict(base)
    for k, v in (over or {}).items():
        out[k] = deep_merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def get_dotted(d, key):
    cur = d
    for part in key.split("."):
        if not isinstance(cur, dict) or part not in cur:
            raise KeyError(key)
        cur = cur[part]
    return cur


def set_dotted(d, key, value):
    """Copy of d with the dotted key set; the key must already exist in d (no silent new keys)."""
    get_dotted(d, key)
    out = json.loads(json.dumps(d))
    cur = out
    parts = key.split(".")
    for part in parts[:-1]:
        cur = cur[part]
    cur[parts[-1]] = value
    return out


def source_hash(*packages):
    """sha1 over the sources of the given (installed) packages: a changed solver reruns what it made."""
    h = hashlib.sha1()
    for pkg in packages:
        root = _package_root(pkg)
        for p in sorted(root.rglob("*.py")):
            h.update(str(p.relative_to(root)).encode())
            h.update(p.read_bytes())
    return h.hexdigest()[:16]


def _package_root(top):
    import importlib.util
    spec = importlib.util.find_spec(top)        # a top-level name: found without importing it
    if spec is None or spec.origin is None:
        raise ConfigError(f"source hash: package {top!r} is not installed")
    return Path(spec.origin).parent


def _module_file(name, roots):
    """The file of module `name` inside one of `roots` ({top-level package: its directory}), or None."""
    top, _, rest = name.partition(".")
    if top not in roots:
        return None
    base = roots[top].joinpath(*rest.split(".")) if rest else roots[top]
    for cand in (base.with_suffix(".py"), base / "__init__.py"):
        if cand.is_file():
            return cand
    return None


def _imported_names(path, modname):
    """Every module name a file imports, at module level or inside functions (lazy imports count:
    they run when the command does). `from a import b` yields a and a.b (b may be a submodule)."""
    import ast
    is_pkg = path.name == "__init__.py"
    pkg = modname if is_pkg else modname.rpartition(".")[0]
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            for a in node.names:
                yield a.name
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                parts = pkg.split(".")
                base = ".".join(parts[:len(parts) - (node.level - 1)])
                mod = f"{base}.{node.module}" if node.module else base
            else:
                mod = node.module
            yield mod
            for a in node.names:
                yield f"{mod}.{a.name}"


def module_closure(roots, packages):
    """{module name: file} of the modules `roots` run: their imports, followed inside `packages`,
    with each module's parent packages (importing a.b runs a/__init__.py)."""
    dirs = {top: _package_root(top) for top in packages}
    todo, seen = list(roots), {}
    while todo:
        name = todo.pop()
        parts = name.split(".")
        for i in range(1, len(parts) + 1):
            sub = ".".join(parts[:i])
            if sub in seen:
                continue
            f = _module_file(sub, dirs)
            if f is None:
                continue
            seen[sub] = f
            todo.extend(_imported_names(f, sub))
    missing = [r for r in roots if r not in seen]
    if missing:
        raise ConfigError(f"source hash: module(s) {missing} not found in packages {list(packages)}")
    return seen


def module_source_hash(roots, packages):
    """sha1 over the files `roots` import (module_closure): the solver a rule runs, and nothing else.
    So adding a post-processing tool to fluid_stage/ does not invalidate cached flume files, while a
    change to the SPH loops, the wavemaker or the field writer does."""
    h = hashlib.sha1()
    for name, f in sorted(module_closure(roots, packages).items()):
        h.update(name.encode())
        h.update(f.read_bytes())
    return h.hexdigest()[:16]


def _all_cases(cfg):
    """Every case the cases file defines, with case_overrides merged."""
    path = Path(cfg["cases_file"])
    if not path.exists():
        raise ConfigError(f"config key cases_file: {cfg['cases_file']!r} does not exist")
    cases = yaml_load(path.read_text())["cases"]
    return deep_merge(cases, cfg.get("case_overrides") or {})


def case_names(cfg):
    """Every case name the cases file (with case_overrides) defines."""
    return sorted(_all_cases(cfg))


# Case keys that belong to the sediment model, not to the wave case: the grain the workflow runs is
# sediment.config's `grain` (a set may change it, config/grain_size.yaml), whatever the case lists.
GRAIN_KEYS = {"D": "grain.diameter", "rho_s": "grain.density"}


def load_cases(cfg):
    """The selected cases, each checked against the fluid stage's case schema (fluid_stage.analytic
    CASE_SCHEMA: T, H, h required, no unknown key) before any job runs."""
    from fluid_stage.analytic import CASE_SCHEMA, AnalyticConfigError, validate
    cases = _all_cases(cfg)
    for name in cfg["cases"]:
        if name not in cases:
            raise ConfigError(f"config key cases: unknown case {name!r}; known cases: "
                              f"{', '.join(sorted(cases))} (from {cfg['cases_file']})")
    for name, over in (cfg.get("case_overrides") or {}).items():
        for key in sorted(set(over or {}) & set(GRAIN_KEYS)):
            raise ConfigError(
                f"config key case_overrides.{name}.{key} = {over[key]!r}: the model grain is not a case "
                f"key (the case's {key} is the grain the paper's Table 2 lists, for the record); set "
                f"sediment.config.{GRAIN_KEYS[key]}, or a set's {GRAIN_KEYS[key]} (config/grain_size.yaml)")
    out = {}
    for name in cfg["cases"]:
        try:
            validate(cases[name], CASE_SCHEMA, f"config key cases.{name} (from {cfg['cases_file']} "
                                               f"and case_overrides)")
        except AnalyticConfigError as e:
            raise ConfigError(str(e)) from None
        out[name] = dict(cases[name], name=name)
    return out


def _fmt_value(v):
    s = json.dumps(v) if not isinstance(v, str) else v
    return "".join(c if c.isalnum() or c in ".-_" else "_" for c in s)


def sediment_sets(cfg):
    """Named sediment configurations {name: stage config} from sediment.sets and sweep.

    ``sediment.sets`` maps a name to dotted keys of ``sediment.config`` and their values;
    ``sweep`` adds one set per value of one dotted key. A key that does not exist in the
    stage's configuration (defaults filled) is an error: no silent new parameters.
    """
    base = SEDIMENT_DEFAULTS(cfg["sediment"]["config"])
    sweep = cfg.get("sweep")
    given = cfg["sediment"].get("sets")
    raw = dict(given) if given is not None else ({} if sweep else {"base": {}})
    if sweep:
        key = sweep["key"]
        try:
            get_dotted(base, key)
        except KeyError:
            raise ConfigError(
                f"config key sweep.key: {key!r} does not exist in the sediment configuration; "
                f"allowed: a dotted key such as {', '.join(_dotted_keys(base)[:12])}, ...") from None
        for v in sweep["values"]:
            raw[f"{key.split('.')[-1]}-{_fmt_value(v)}"] = {key: v}
    sets = {}
    for name, overrides in raw.items():
        c = base
        for key, value in (overrides or {}).items():
            if key in SET_WORKFLOW_KEYS:
                continue                # a workflow key of the set (set_workflow_keys)
            try:
                c = set_dotted(c, key, value)
            except KeyError:
                raise ConfigError(f"config key sediment.sets.{name}: {key!r} does not exist in "
                                  f"the sediment configuration; allowed: a workflow key "
                                  f"({', '.join(SET_WORKFLOW_KEYS)}) or a dotted key such as "
                                  f"{', '.join(_dotted_keys(base)[:12])}, ...") from None
        sets[name] = c
    return sets


# Keys a sediment set may carry besides dotted keys of sediment.config: case-scaled workflow
# settings that otherwise hold for the whole run (sediment.<key>), e.g. a bed-extent study in one
# config: {kn16_bed1p0L: {contact.dt: 1.8e-5, bed_extent_wavelengths: 1.0}}, or a long record
# beside the 60 T one on the same fluid file: {kn16_180T: {contact.dt: 1.8e-5, duration_periods: 180}}.
# `extends: <set>` makes a set's DEM run continue that set's finished run (sediment_stage run
# --extend-from) instead of starting over: {kn16_180T: {contact.dt: 1.8e-5, duration_periods: 180,
# extends: kn16}} costs the 120 T beyond kn16's 60 T only.
SET_WORKFLOW_KEYS = ("bed_extent_wavelengths", "duration_periods", "extends")
_SET_WORKFLOW_UNITS = {"bed_extent_wavelengths": "wavelengths", "duration_periods": "wave periods"}


def set_workflow_keys(cfg):
    """{set name: {workflow key: value}} of the sets that override one (SET_WORKFLOW_KEYS)."""
    out = {}
    sets = cfg["sediment"].get("sets") or {}
    for name, overrides in sets.items():
        for key in SET_WORKFLOW_KEYS:
            if key in (overrides or {}):
                v = overrides[key]
                if key == "extends":
                    if v not in sets or v == name:
                        raise ConfigError(f"config key sediment.sets.{name}.extends = {v!r} is not "
                                          f"allowed: the name of another set of sediment.sets "
                                          f"({', '.join(n for n in sets if n != name) or 'none'})")
                elif v is not None and (isinstance(v, bool) or not isinstance(v, (int, float))
                                        or v <= 0):
                    raise ConfigError(f"config key sediment.sets.{name}.{key} = {v!r} is not "
                                      f"allowed: a number > 0 ({_SET_WORKFLOW_UNITS[key]}) or null")
                out.setdefault(name, {})[key] = v
    for name in out:                                 # no chain of extensions may loop
        seen, cur = [name], out[name].get("extends")
        while cur is not None:
            if cur in seen:
                raise ConfigError(f"config key sediment.sets.{name}.extends: the sets extend "
                                  f"each other in a loop ({' -> '.join(seen + [cur])})")
            seen.append(cur)
            cur = out.get(cur, {}).get("extends")
    return out


def _dotted_keys(d, prefix=""):
    out = []
    for k, v in d.items():
        if isinstance(v, dict) and v:
            out += _dotted_keys(v, f"{prefix}{k}.")
        else:
            out.append(prefix + k)
    return out


def short_hash(obj):
    return hashlib.sha1(json.dumps(obj, sort_keys=True).encode()).hexdigest()[:10]
