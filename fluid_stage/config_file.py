"""Reading a fluid-stage YAML config file: one named section plus optional ``cases:``.

Shared by the flume (section ``flume:``) and the analytic source (section ``analytic:``): the
section is that key if present, otherwise the whole file minus ``cases:``; ``cases:`` is merged
over config/cases.yaml by the caller. Every problem raises ``error`` naming the key or file.
"""
from __future__ import annotations

from pathlib import Path


def _yaml12_float_loader():
    """SafeLoader whose implicit floats include an exponent without a '.' (YAML 1.2)."""
    import re

    import yaml

    class _Loader(yaml.SafeLoader):
        pass
    _Loader.add_implicit_resolver(
        "tag:yaml.org,2002:float", re.compile(r"^[-+]?[0-9][0-9_]*(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
        list("-+0123456789"))
    return _Loader


_YAML_LOADER = _yaml12_float_loader()


def yaml_load(text):
    """``yaml.safe_load`` that reads ``1e-5`` as a number, as YAML 1.2 and every SPH/DEM user does
    (PyYAML follows YAML 1.1, whose floats need a '.': it read ``dt: 1e-5`` as the text '1e-5',
    which the schema then refused as "not a number")."""
    import yaml
    return yaml.load(text, Loader=_YAML_LOADER)


def read_yaml(path, error: type[Exception], what: str):
    """The parsed YAML document of the file at ``path``. A missing path, a directory, a binary or
    unreadable file or bad YAML raise one one-line ``error`` starting with ``what``."""
    import yaml
    path = Path(path)
    if not path.exists():
        raise error(f"{what}: file does not exist")
    if not path.is_file():
        kind = "a directory" if path.is_dir() else "not a regular file"
        raise error(f"{what}: is {kind}; allowed a YAML file")
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        text = "\x00"
    except OSError as e:
        raise error(f"{what}: cannot be read ({e.strerror})") from None
    if "\x00" in text:
        raise error(f"{what}: is a binary file, not text; allowed a YAML file")
    try:
        return yaml_load(text)
    except yaml.YAMLError as e:
        raise error(f"{what}: not valid YAML ({' '.join(str(e).split())})") from None


def read_section(path, name: str, error: type[Exception]):
    """(section dict, extra cases dict) of the YAML file at ``path``."""
    path = Path(path)
    doc = read_yaml(path, error, f"--config = {str(path)!r}")
    if doc is None:
        return {}, {}
    if not isinstance(doc, dict):
        raise error(f"--config = {str(path)!r}: top level must be a mapping")
    extra = doc.get("cases") or {}
    if not isinstance(extra, dict):
        raise error(f"cases = {extra!r}: must be a mapping name -> {{T, H, h}}")
    section = doc[name] if name in doc else {k: v for k, v in doc.items() if k != "cases"}
    section = section or {}
    if not isinstance(section, dict):
        raise error(f"{name} = {section!r}: must be a mapping")
    return dict(section), extra
