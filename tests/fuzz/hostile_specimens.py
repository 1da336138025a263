#!/usr/bin/python3
"""Writes the hostile specimens of the fuzz corpus (regression inputs of the HDF5 loader, also rebuilt by
tests/specimen/test_specimen.cpp): three_particles.h5 (from specimen_seeds) with one object edited. Debian's h5py.
    hostile_specimens.py FOLDER   (the folder specimen_seeds wrote; the build's tests/fuzz/corpus/specimen)"""
import shutil
import sys
from pathlib import Path

import h5py
import numpy as np

corpus = Path(sys.argv[1])


def variant(name, edit):
    shutil.copy(corpus / "three_particles.h5", corpus / name)
    with h5py.File(corpus / name, "r+") as f:
        edit(f)


def null_config(f):  # a string never written reads as a null pointer
    del f["config"]
    f.create_dataset("config", shape=(), dtype=h5py.string_dtype())


def array_version(f):  # four values where one belongs
    del f.attrs["format_version"]
    f.attrs.create("format_version", np.array([1, 1, 1, 1], dtype=np.int64))


def array_strings(f):
    del f.attrs["aerobpm_version"]
    f.attrs.create("aerobpm_version", ["0.1.0"] * 4, dtype=h5py.string_dtype())


def unstored_rows(f):  # 2^27 rows claimed, none stored (3 GB as doubles)
    del f["particles/position"]
    f.create_dataset("particles/position", shape=(2**27, 3), dtype="f8")


variant("null_config_string.h5", null_config)
variant("array_version_attribute.h5", array_version)
variant("array_string_attribute.h5", array_strings)
variant("unstored_rows.h5", unstored_rows)
