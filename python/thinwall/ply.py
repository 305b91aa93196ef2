"""The one PLY writer of the Python package: a triangle mesh with per-vertex colours and any
number of raw per-vertex values as extra ``double`` vertex properties (binary little endian;
MeshLab, CloudCompare and Open3D read it)."""
from __future__ import annotations

import numpy as np

from ._files import write_atomically


def colours_for(values, cmap="viridis", log=False, vmin=None, vmax=None) -> np.ndarray:
    """nv x 3 uint8 colours of per-vertex values through a matplotlib colour map over [vmin,
    vmax] (default: the finite range; log10 scale when log); +inf takes the top colour, other
    non-finite values grey."""
    from matplotlib import colormaps
    values = np.asarray(values, float)
    transform = np.log10 if log else (lambda v: np.asarray(v, float))
    usable = np.isfinite(values) & (values > 0 if log else True)
    shown = np.full(values.shape, np.nan)
    shown[usable] = transform(values[usable])
    finite = shown[usable]
    low = float(transform(vmin)) if vmin is not None else (finite.min() if finite.size else 0.0)
    high = float(transform(vmax)) if vmax is not None else (finite.max() if finite.size else 1.0)
    t = np.clip((shown - low) / ((high - low) or 1.0), 0.0, 1.0)
    t[np.isposinf(values)] = 1.0
    rgb = (colormaps[cmap](np.nan_to_num(t, nan=0.0))[:, :3] * 255).round().astype(np.uint8)
    rgb[np.isnan(t)] = 128
    return rgb


def write_ply(path, vertices, faces, colours=None, properties=None) -> None:
    """Writes ``vertices`` (nv x 3), ``faces`` (nf x 3), optional ``colours`` (nv x 3 uint8) and
    ``properties`` ({name: nv values}, stored as double) to ``path`` via a temporary file."""
    vertices = np.asarray(vertices, dtype="<f8").reshape(-1, 3)
    faces = np.asarray(faces, dtype="<i4").reshape(-1, 3)
    nv = len(vertices)
    fields = [("x", "<f8"), ("y", "<f8"), ("z", "<f8")]
    if colours is not None:
        colours = np.asarray(colours, dtype=np.uint8).reshape(nv, 3)
        fields += [("red", "u1"), ("green", "u1"), ("blue", "u1")]
    properties = dict(properties or {})
    for name, values in properties.items():
        if len(values) != nv:
            raise ValueError(f"PLY property '{name}' has {len(values)} values for {nv} vertices")
        if not name.isidentifier():
            raise ValueError(f"PLY property name '{name}' must be an identifier")
        fields.append((name, "<f8"))
    record = np.empty(nv, dtype=fields)
    record["x"], record["y"], record["z"] = vertices.T
    if colours is not None:
        record["red"], record["green"], record["blue"] = colours.T
    for name, values in properties.items():
        record[name] = np.asarray(values, float)
    ply_type = {"<f8": "double", "u1": "uchar"}
    header = ["ply", "format binary_little_endian 1.0", "comment written by thinwall",
              f"element vertex {nv}"]
    header += [f"property {ply_type[kind]} {name}" for name, kind in fields]
    header += [f"element face {len(faces)}", "property list uchar int vertex_indices",
               "end_header"]
    face_record = np.empty(len(faces), dtype=[("n", "u1"), ("v", "<i4", (3,))])
    face_record["n"] = 3
    face_record["v"] = faces

    def write(out):
        out.write(("\n".join(header) + "\n").encode("ascii"))
        out.write(record.tobytes())
        out.write(face_record.tobytes())
    write_atomically(path, write)


def read_ply_header(path) -> list:
    """The header lines of a PLY file (for checks and tests)."""
    lines = []
    with open(path, "rb") as f:
        for raw in f:
            line = raw.decode("ascii").rstrip("\n")
            lines.append(line)
            if line == "end_header":
                break
    return lines
