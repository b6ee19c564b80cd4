"""What the plotting scripts (tools/plot_*.py) share: reading a coldgas HDF5 file and its
attributes, the scenario kept in it, describing a figure in text (--describe), and writing the
image the way coldgas writes its files (io/output_file.hpp), with the same exit statuses:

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


def figure_description(figure):
    """What `figure` shows, one line each, for --describe (and the tests): the titles, every axis
    label, every legend entry and every text drawn (annotations, contour labels, notes)."""
    lines = []
    figures = [figure]
    while figures:  # the figure and its subfigures: their titles and texts
        node = figures.pop(0)
        if getattr(node, "_suptitle", None) is not None and node._suptitle.get_text():
            lines.append(f"title: {node._suptitle.get_text()}")
        lines.extend(f"text: {text.get_text()}" for text in node.texts
                     if text.get_text() and text is not getattr(node, "_suptitle", None))
        figures.extend(getattr(node, "subfigs", []))
    for number, axis in enumerate(figure.axes):  # every axes of the figure and its subfigures
        box = axis.get_position()  # where it is drawn, in figure fractions: twins share it
        where = f"axes {number} [{box.x0:.3f} {box.y0:.3f} {box.x1:.3f} {box.y1:.3f}]"
        for place in ("left", "center", "right"):
            if axis.get_title(place):
                lines.append(f"{where} title: {axis.get_title(place)}")
        for name, label, limits in (("x", axis.get_xlabel(), axis.get_xlim()),
                                    ("y", axis.get_ylabel(), axis.get_ylim())):
            if label:
                lines.append(f"{where} {name} label: {label}")
                lines.append(f"{where} {name} range: {min(limits):.6g} to {max(limits):.6g}")
        legend = axis.get_legend()
        if legend is not None:
            lines.extend(f"{where} legend: {text.get_text()}" for text in legend.get_texts())
        lines.extend(f"{where} text: {text.get_text()}" for text in axis.texts if text.get_text())
    return lines


def run(name, main):
    """Runs `main()` (which returns the image path it wrote, or that path and the lines of
    --describe), prints them, and turns the errors into messages and exit statuses (see above)."""
    try:
        output = main()
    except InputError as error:
        print(f"{name}: {error}", file=sys.stderr)
        return 2
    except OutputError as error:
        print(f"{name}: {error}", file=sys.stderr)
        return 1
    output, description = output if isinstance(output, tuple) else (output, [])
    try:
        for line in description:
            print(line)
        print(output)
        sys.stdout.flush()
    except OSError as error:  # a full disk, a closed pipe
        print(f"{name}: cannot write standard output: {error.strerror or error}", file=sys.stderr)
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # nothing left to flush at exit
        return 1
    return 0
