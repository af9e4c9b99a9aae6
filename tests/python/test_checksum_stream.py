#!/usr/bin/env python3
"""Recomputes the content checksum of granjam packing files from the documented byte stream.

Usage: test_checksum_stream.py FILE-FORMAT.md PACKING.h5...

For each file: the SHA-256 of the stream that docs/file-format.md ("Content checksum") describes,
built here from its prose with h5py and numpy (the dataset types are those of the layout table,
checked against the file), must equal the file's root attribute content_checksum; so must the
checker that the page itself gives in Python (its ```python block defining content_checksum,
extracted and run as it is). The files are written by the C++ test
packing_checksum_sample.write_for_python (tests/unit/test_packing_checksum_fields.cpp), see
run_checksum_stream.sh. Prints "N passed, M failed" and exits with 1 when a check fails.
"""
import hashlib
import re
import struct
import sys

import h5py
import numpy as np

from check_tally import Tally

TALLY = Tally()
check = TALLY.check


# The layout table of docs/file-format.md: dataset -> (numpy kind, element size).
DOCUMENTED_TYPES = {
    "box/lengths": ("f", 8),
    "particles/position": ("f", 8),
    "particles/radius": ("f", 8),
    "particles/velocity": ("f", 8),
    "particles/angular_velocity": ("f", 8),
    "particles/mass": ("f", 8),
    "particles/id": ("u", 4),
    "contacts/pairs": ("u", 4),
    "contacts/normal_force": ("f", 8),
    "contacts/tangential_force": ("f", 8),
    "contacts/sliding": ("u", 1),
}


class Stream:
    def __init__(self):
        self.bytes = bytearray()

    def u64(self, v):
        self.bytes += int(v).to_bytes(8, "little", signed=False)

    def str(self, s):
        b = s.encode("utf-8")
        self.u64(len(b))
        self.bytes += b


def stream_checksum(path):
    s = Stream()
    with h5py.File(path, "r") as f:
        s.str("granjam packing v1")
        # Group by group in the order box, particles, contacts, protocol; names in byte order.
        names = []
        for group in ("box", "particles", "contacts", "protocol"):
            if group in f:
                names += [group + "/" + k for k in sorted(f[group].keys(), key=lambda k: k.encode("utf-8"))]
        everything = []
        f.visititems(lambda name, obj: everything.append(name) if isinstance(obj, h5py.Dataset) else None)
        check(sorted(everything) == sorted(names), f"{path}: every dataset of the file is in a documented group")
        s.u64(len(names))
        for name in names:
            data = f[name]
            kind, size = DOCUMENTED_TYPES.get(name, ("f", 8))  # protocol/<name>: float64 series
            check((data.dtype.kind, data.dtype.itemsize) == (kind, size),
                  f"{path}: {name} is stored as {data.dtype}, documented kind {kind} size {size}")
            s.str(name)
            s.bytes += kind.encode("ascii")
            s.u64(size)
            s.u64(len(data.shape))
            for d in data.shape:
                s.u64(d)
            little = np.dtype(f"<{kind}{size}")
            s.bytes += np.ascontiguousarray(data[()], dtype=little).tobytes(order="C")
        # Root attributes but content_checksum, dim included, sorted by name (byte order).
        keys = sorted((k for k in f.attrs.keys() if k != "content_checksum"), key=lambda k: k.encode("utf-8"))
        check("dim" in keys, f"{path}: the dim attribute is there")
        s.u64(len(keys))
        for k in keys:
            v = f.attrs[k]
            s.str(k)
            if isinstance(v, (str, bytes)):
                s.bytes += b"s"
                s.str(v if isinstance(v, str) else v.decode("utf-8"))
            elif isinstance(v, (np.integer, int)):
                s.bytes += b"i" + struct.pack("<q", int(v))
            else:
                s.bytes += b"f" + struct.pack("<d", float(v))
        stored = f.attrs.get("content_checksum")
    return "sha256:" + hashlib.sha256(bytes(s.bytes)).hexdigest(), stored


def documented_checker(markdown_path):
    """The content_checksum function of the page's ```python block, run as written."""
    text = open(markdown_path, encoding="utf-8").read()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    block = next((b for b in blocks if "def content_checksum" in b), None)
    check(block is not None, f"{markdown_path} has a ```python block defining content_checksum")
    if block is None:
        return None
    definition = block.split("\ncomputed, stored =")[0]  # the function, not the example call
    scope = {}
    exec(compile(definition, markdown_path + " (content_checksum block)", "exec"), scope)
    return scope["content_checksum"]


def main(markdown_path, paths):
    documented = documented_checker(markdown_path)
    for path in paths:
        computed, stored = stream_checksum(path)
        check(isinstance(stored, str) and re.fullmatch(r"sha256:[0-9a-f]{64}", stored) is not None,
              f"{path}: content_checksum is sha256:<64 hex> ({stored!r})")
        check(computed == stored, f"{path}: the documented stream gives {computed}, the file says {stored}")
        if documented is not None:
            doc_computed, doc_stored = documented(path)
            check(doc_computed == stored and doc_stored == stored,
                  f"{path}: the checker of the documentation gives {doc_computed}, the file says {stored}")
    return TALLY.summary("test_checksum_stream: ")


if __name__ == "__main__":
    if len(sys.argv) < 3:
        print(__doc__)
        sys.exit(2)
    sys.exit(main(sys.argv[1], sys.argv[2:]))
