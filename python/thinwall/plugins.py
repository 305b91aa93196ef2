"""Contact-patch plugins: discovery (every plugin found and every refused file) and the folders
searched."""
from __future__ import annotations

import os
from ctypes import byref, c_char_p
from dataclasses import dataclass

from . import _abi
from ._abi import lib


@dataclass(frozen=True)
class PluginRecord:
    """One file met by the plugin discovery: a loaded plugin or a refusal."""
    path: str
    name: str | None = None
    description: str | None = None
    abi_version: int | None = None
    refusal: str | None = None

    @property
    def abi(self) -> str | None:
        """The ABI version as 'major.minor'."""
        return None if self.abi_version is None else f"{self.abi_version >> 16}.{self.abi_version & 0xffff}"


def plugins(extra_paths=None) -> list:
    """Every plugin file found (extra paths, the build's plugin folder, THINWALL_PLUGIN_PATH),
    as :class:`PluginRecord` (``refusal`` set for files that were refused)."""
    records = []

    def found(_user, path, info, refusal):
        if info:
            i = info.contents
            records.append(PluginRecord(os.fsdecode(path), i.name.decode("utf-8", "replace"),
                                        i.description.decode("utf-8", "replace"), i.abi_version))
        else:
            records.append(PluginRecord(os.fsdecode(path),
                                        refusal=refusal.decode("utf-8", "replace")))
        return 0

    if extra_paths and not isinstance(extra_paths, str):
        extra_paths = ":".join(os.fspath(p) for p in extra_paths)
    callback = _abi.PLUGIN_FOUND_FN(found)
    lib.tw_plugins_discover(os.fsencode(extra_paths) if extra_paths else None, callback, None)
    return records


def plugin_folders() -> list:
    """The folders searched for plugins, in order."""
    text = c_char_p()
    lib.tw_plugin_folders(byref(text))
    return [p for p in (text.value or b"").decode().split(":") if p]
