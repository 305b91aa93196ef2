"""Ownership of C handles and numpy views of library-owned memory, shared by every class that
wraps a handle (Mesh, Model, StiffnessMap, Gripper, Grasps)."""
from __future__ import annotations

import ctypes
from ctypes import c_void_p

import numpy as np

class Handle:
    """Owns (or borrows, keeping its owner alive) one C handle and frees it when unreachable."""

    def __init__(self, pointer, release=None, owner=None):
        self.pointer = c_void_p(pointer.value if isinstance(pointer, c_void_p) else pointer)
        self._release = release
        self._owner = owner

    def __del__(self):
        if self._release is not None and self.pointer:
            self._release(self.pointer)
            self.pointer = c_void_p()


class View:
    """An __array_interface__ over library memory that keeps the memory's owner alive."""

    def __init__(self, address, shape, typestr, owner):
        self.__array_interface__ = {"data": (address, True), "shape": shape,
                                    "typestr": typestr, "version": 3}
        self._owner = owner


def address(pointer) -> int:
    """The address a ctypes pointer holds (0 for NULL)."""
    return ctypes.cast(pointer, c_void_p).value or 0


def view(address, shape, dtype, owner):
    """A read-only numpy array over library memory at address, keeping owner alive."""
    if int(np.prod(shape)) == 0 or not address:
        empty = np.empty(shape, dtype=dtype)
        empty.flags.writeable = False
        return empty
    return np.asarray(View(address, shape, np.dtype(dtype).str, owner))


class Wrapper:
    """Base of the classes wrapping one C handle, held as ``self._handle`` (a :class:`Handle`)."""

    @property
    def handle(self) -> c_void_p:
        """The C handle (valid while this object lives)."""
        return self._handle.pointer


class OnMesh(Wrapper):
    """A wrapper whose handle lives on a mesh, held as ``self._mesh`` (a borrowed Mesh)."""

    @property
    def mesh(self):
        """The thinwall.Mesh this lives on (for a map: after the model's cleaning and remeshing)."""
        return self._mesh
