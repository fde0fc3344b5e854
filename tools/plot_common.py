"""What the plotting scripts share: the file to read and the picture to write from the
command line (`SCRIPT FILE.h5 [OUT.png]`, OUT defaulting to FILE.png), and HDF5 text
attributes as str whichever way h5py returns them."""
import sys


def input_and_output(doc):
    if len(sys.argv) < 2:
        sys.exit(doc)
    path = sys.argv[1]
    return path, sys.argv[2] if len(sys.argv) > 2 else path.rsplit(".", 1)[0] + ".png"


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)
