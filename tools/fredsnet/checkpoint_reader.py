# SPDX-License-Identifier: Apache-2.0
"""Reads a torch.save zip checkpoint without running code from it.

torch 1.13's weights_only loader refuses plain floats (pickle opcode BINFLOAT), which
any training-arguments dict holds, and this build's torch.load ignores a custom
pickle_module; so the archive is read here: data.pkl through an unpickler that admits
only data and tensor-rebuilding globals, storages from the zip records.
"""

import pickle
import zipfile

import torch

_ALLOWED = {
    ("collections", "OrderedDict"),
    ("torch._utils", "_rebuild_tensor_v2"),
    ("torch._utils", "_rebuild_parameter"),
    ("torch", "Size"),
    ("torch", "device"),
    ("argparse", "Namespace"),
    ("copyreg", "_reconstructor"),
    ("builtins", "object"),
    ("builtins", "set"),
    ("builtins", "frozenset"),
    ("builtins", "slice"),
    ("_codecs", "encode"),
}
_STORAGE_DTYPES = {
    "DoubleStorage": torch.float64, "FloatStorage": torch.float32,
    "HalfStorage": torch.float16, "BFloat16Storage": torch.bfloat16,
    "LongStorage": torch.int64, "IntStorage": torch.int32, "ShortStorage": torch.int16,
    "CharStorage": torch.int8, "ByteStorage": torch.uint8, "BoolStorage": torch.bool,
}


class _StorageType:
    def __init__(self, dtype):
        self.dtype = dtype


class _Unpickler(pickle.Unpickler):
    def __init__(self, file, archive: zipfile.ZipFile, prefix: str):
        super().__init__(file, encoding="utf-8")
        self.archive, self.prefix, self.storages = archive, prefix, {}

    def find_class(self, module, name):
        if module == "torch" and name in _STORAGE_DTYPES:
            return _StorageType(_STORAGE_DTYPES[name])
        if (module, name) in _ALLOWED:
            return super().find_class(module, name)
        raise pickle.UnpicklingError("global %s.%s is not allowed in a checkpoint"
                                     % (module, name))

    def persistent_load(self, saved_id):
        if not (isinstance(saved_id, tuple) and saved_id and saved_id[0] == "storage"):
            raise pickle.UnpicklingError("unexpected persistent id %r" % (saved_id,))
        storage_type, key = saved_id[1], saved_id[2]
        if not isinstance(storage_type, _StorageType):
            raise pickle.UnpicklingError("storage of unknown type %r" % (storage_type,))
        if key not in self.storages:
            data = self.archive.read("%sdata/%s" % (self.prefix, key))
            if data:
                flat = torch.frombuffer(bytearray(data), dtype=storage_type.dtype)
            else:
                flat = torch.empty(0, dtype=storage_type.dtype)
            self.storages[key] = flat.storage()
        return self.storages[key]


def load(path: str):
    """The checkpoint's object; raises pickle.UnpicklingError on anything but plain data."""
    if not zipfile.is_zipfile(path):
        raise pickle.UnpicklingError("not a torch zip checkpoint (legacy torch.save format)")
    with zipfile.ZipFile(path) as archive:
        pkl = [n for n in archive.namelist() if n.endswith("data.pkl")]
        if len(pkl) != 1:
            raise pickle.UnpicklingError("expected one data.pkl in the archive, found %d"
                                         % len(pkl))
        prefix = pkl[0][:-len("data.pkl")]
        if prefix + "byteorder" in archive.namelist():
            if archive.read(prefix + "byteorder").strip() != b"little":
                raise pickle.UnpicklingError("big-endian checkpoints are not supported")
        with archive.open(pkl[0]) as f:
            return _Unpickler(f, archive, prefix).load()
