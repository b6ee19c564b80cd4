"""What the plotting scripts (tools/plot_pressure_decay.py, tools/plot_sweep.py) share: reading a
coldgas HDF5 file and its attributes, the scenario kept in it, and writing the image the way
coldgas writes its files (tools/io/output_file.hpp), with the same exit statuses:

  2  bad input: no such file, not the file the script reads, an -o that is not a regular file
     (a FIFO, a device, a directory) or is in a missing or read-only directory -- found before
     any drawing;
  1  the image could not be written (a full disk): nothing half-written is left, an old image
     of the same name is untouched; or standard output could not be written.

An -o that is a symbolic link is followed: the file it names is replaced, the link stays. The
image is written under a temporary name beside that file (.NAME.PID.tmp) and renamed into place.
"""

import os
import pathlib
import stat
import sys
import tomllib

import h5py


class InputError(Exception):
    """Bad input: the message says what is wrong with which file. Exit status 2."""


class OutputError(Exception):
    """The image could not be written. Exit status 1."""


def text_of(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def text_attribute(node, name, default=""):
    return text_of(node.attrs.get(name, default))


def open_hdf5(path, kind, groups):
    """The HDF5 file at `path`, open for reading; InputError unless it is one and has every one of
    `groups` (the file is a coldgas `kind` file: "result", "sweep")."""
    if not pathlib.Path(path).is_file():
        raise InputError(f"no such file: {path}")
    try:
        file = h5py.File(path, "r")
    except OSError as error:
        raise InputError(f"{path} is not an HDF5 file ({error})") from None
    for group in groups:
        if group not in file:
            file.close()
            raise InputError(f"{path} is not a coldgas {kind} file: it has no /{group} group")
    return file


def scenario_of(file):
    """The scenario as a dict, from the TOML the file keeps in its root attribute scenario_text;
    {} when it has none that parses."""
    try:
        return tomllib.loads(text_attribute(file, "scenario_text"))
    except tomllib.TOMLDecodeError:
        return {}


def resolve_output(path):
    """What `path` names once its symbolic links are followed (at most 40), as coldgas does."""
    resolved = pathlib.Path(path)
    for _ in range(40):
        if not resolved.is_symlink():
            break
        link = pathlib.Path(os.readlink(resolved))
        resolved = link if link.is_absolute() else resolved.parent / link
    return resolved


def check_output(path):
    """InputError unless `path` names a regular file or nothing, in an existing directory this
    process may write in: checked before anything is drawn."""
    target = resolve_output(path)
    through = "" if str(target) == str(path) else f" (a link to '{target}')"
    try:
        mode = os.lstat(target).st_mode
    except FileNotFoundError:
        mode = None
    if mode is not None and stat.S_ISDIR(mode):
        raise InputError(f"-o {path}{through}: is a directory; expected a file name")
    if mode is not None and not stat.S_ISREG(mode):
        raise InputError(f"-o {path}{through}: is not a regular file; only a regular file is replaced")
    directory = target.parent
    if not directory.is_dir():
        raise InputError(f"-o {path}: the directory '{directory}' does not exist")
    if not os.access(directory, os.W_OK | os.X_OK, effective_ids=os.access in os.supports_effective_ids):
        raise InputError(f"-o {path}: the directory '{directory}' is not writable")


def save_figure(figure, path, dpi):
    """Draws `figure` into `path` (its format from the suffix) under a temporary name beside the
    file it names, then renames it onto that file. OutputError when writing fails."""
    target = resolve_output(path)
    temporary = target.parent / f".{target.name}.{os.getpid()}.tmp"
    try:
        figure.savefig(temporary, dpi=dpi, format=target.suffix.lstrip(".").lower() or None)
        if not target.is_symlink() and target.exists() and not target.is_file():
            raise OutputError(f"cannot replace '{target}': it is no longer a regular file")
        os.replace(temporary, target)
    except OSError as error:
        raise OutputError(f"cannot write {path}: {error.strerror or error}") from None
    finally:
        temporary.unlink(missing_ok=True)


def run(name, main):
    """Runs `main()` (which returns the image path it wrote), prints that path, and turns the
    errors into messages and exit statuses (see above)."""
    try:
        output = main()
    except InputError as error:
        print(f"{name}: {error}", file=sys.stderr)
        return 2
    except OutputError as error:
        print(f"{name}: {error}", file=sys.stderr)
        return 1
    try:
        print(output)
        sys.stdout.flush()
    except OSError as error:  # a full disk, a closed pipe
        print(f"{name}: cannot write standard output: {error.strerror or error}", file=sys.stderr)
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # nothing left to flush at exit
        return 1
    return 0
