"""Reading a fluid-stage YAML config file: one named section plus optional ``cases:``.

Shared by the flume (section ``flume:``) and the analytic source (section ``analytic:``): the
section is that key if present, otherwise the whole file minus ``cases:``; ``cases:`` is merged
over config/cases.yaml by the caller. Every problem raises ``error`` naming the key or file.
"""
from __future__ import annotations

from pathlib import Path

from field_contract.yaml12 import yaml_load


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
