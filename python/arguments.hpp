#pragma once
/// The Python module's arguments read as the command line reads its own (issue 20 items 17-20),
/// for python/coldgas_module.cpp alone:
/// - a path is a str, bytes or os.PathLike, any file name the command line takes: a str is the
///   file system's encoding of the bytes with surrogateescape (PEP 383), as os.fsencode reads it,
///   so a name that is not UTF-8 comes through as its bytes;
/// - text for the scenario (set= values and keys, TOML text) is UTF-8 with surrogateescape too,
///   so the loader refuses what is not UTF-8 with the command line's own message;
/// - the integer arguments are checked by app/arguments.hpp, the command line's table;
/// - C++ messages and JSON strings come back as str with surrogateescape (the bytes of a file
///   name that is not UTF-8 survive, os.fsencode gives them back).
/// Everything refused here raises coldgas.ScenarioError (bad input, exit status 2 on the command
/// line).

#include <Python.h>

#include <cstdint>
#include <string>
#include <string_view>

#include <fmt/format.h>
#include <pybind11/pybind11.h>

#include "app/arguments.hpp"
#include "scenario/scenario.hpp"

namespace coldgas::python {

namespace py = pybind11;

/// A Python str of `text`'s bytes, UTF-8 with surrogateescape.
inline py::str Text(std::string_view text) {
  PyObject* decoded = PyUnicode_DecodeUTF8(text.data(), static_cast<Py_ssize_t>(text.size()), "surrogateescape");
  if (decoded == nullptr) throw py::error_already_set();
  return py::reinterpret_steal<py::str>(decoded);
}

/// repr(value), for a message.
inline std::string Repr(const py::handle& value) {
  PyObject* repr = PyObject_Repr(value.ptr());
  if (repr == nullptr) {
    PyErr_Clear();
    return "<unprintable>";
  }
  const py::object owned = py::reinterpret_steal<py::object>(repr);
  PyObject* bytes = PyUnicode_AsEncodedString(repr, "utf-8", "backslashreplace");
  if (bytes == nullptr) {
    PyErr_Clear();
    return "<unprintable>";
  }
  const py::bytes owned_bytes = py::reinterpret_steal<py::bytes>(bytes);
  return std::string(owned_bytes);
}

/// The bytes of `bytes`.
inline std::string BytesOf(const py::handle& bytes) {
  char* data = nullptr;
  Py_ssize_t size = 0;
  if (PyBytes_AsStringAndSize(bytes.ptr(), &data, &size) != 0) throw py::error_already_set();
  return std::string(data, static_cast<std::size_t>(size));
}

/// The bytes of a str, UTF-8 with surrogateescape; a surrogate that escape cannot have made
/// ('\ud800') passes as itself (surrogatepass), bytes that are not UTF-8 for the loader to refuse.
inline std::string EncodedText(const py::handle& text) {
  PyObject* bytes = PyUnicode_AsEncodedString(text.ptr(), "utf-8", "surrogateescape");
  if (bytes == nullptr) {
    PyErr_Clear();
    bytes = PyUnicode_AsEncodedString(text.ptr(), "utf-8", "surrogatepass");
  }
  if (bytes == nullptr) throw py::error_already_set();
  return BytesOf(py::reinterpret_steal<py::bytes>(bytes));
}

/// A path argument (str, bytes or os.PathLike) as the bytes of the file name; throws ScenarioError
/// naming `keyword` for anything else, or a str the file system's encoding cannot make bytes of.
inline std::string PathArgument(const py::handle& path, std::string_view keyword) {
  py::object value = py::reinterpret_borrow<py::object>(path);
  if (!PyUnicode_Check(value.ptr()) && !PyBytes_Check(value.ptr()) && PyObject_HasAttrString(value.ptr(), "__fspath__")) {
    PyObject* fspath = PyOS_FSPath(value.ptr());
    if (fspath == nullptr) throw py::error_already_set();
    value = py::reinterpret_steal<py::object>(fspath);
  }
  std::string bytes;
  if (PyBytes_Check(value.ptr())) {
    bytes = BytesOf(value);
  } else if (PyUnicode_Check(value.ptr())) {
    PyObject* encoded = PyUnicode_EncodeFSDefault(value.ptr());
    if (encoded == nullptr) {
      PyErr_Clear();
      throw ScenarioError(fmt::format("{}={}: not a file name this system can encode (a lone surrogate)", keyword,
                                      Repr(path)));
    }
    bytes = BytesOf(py::reinterpret_steal<py::bytes>(encoded));
  } else {
    throw ScenarioError(fmt::format("{}={}: expected a path (str, bytes or os.PathLike)", keyword, Repr(path)));
  }
  if (bytes.find('\0') != std::string::npos) {
    throw ScenarioError(fmt::format("{}={}: a file name holds no NUL byte", keyword, Repr(path)));
  }
  return bytes;
}

/// An optional path: "" for None.
inline std::string OptionalPathArgument(const py::handle& path, std::string_view keyword) {
  return path.is_none() ? std::string() : PathArgument(path, keyword);
}

/// An integer argument (an int or anything with __index__, not a bool) checked against the
/// command line's range (app/arguments.hpp); throws ScenarioError "threads=-5: expected an
/// integer in [0, 4096]".
inline std::uint64_t IntegerArgumentValue(const py::handle& value, const IntegerArgument& argument) {
  if (PyBool_Check(value.ptr()) || !PyIndex_Check(value.ptr())) {
    return CheckIntegerArgument(argument, ArgumentSource::kPython, "", Repr(value));  // throws
  }
  PyObject* index = PyNumber_Index(value.ptr());
  if (index == nullptr) throw py::error_already_set();
  const py::object owned = py::reinterpret_steal<py::object>(index);
  return CheckIntegerArgument(argument, ArgumentSource::kPython, py::str(owned).cast<std::string>());
}

/// A real number argument (int, float, numpy scalars; not a bool or text) as a double; throws
/// ScenarioError "<command>: <keyword>=<repr>: expected a number" otherwise.
inline double NumberArgument(const py::handle& value, std::string_view command, std::string_view keyword) {
  if (!PyBool_Check(value.ptr()) && !PyUnicode_Check(value.ptr()) && !PyBytes_Check(value.ptr())) {
    const double number = PyFloat_AsDouble(value.ptr());
    if (!(number == -1.0 && PyErr_Occurred())) return number;
    PyErr_Clear();
  }
  throw ScenarioError(fmt::format("{}: {}={}: expected a number", command, keyword, Repr(value)));
}

/// For ParallelMap's progress callback, which runs on the calling thread between the runs with the
/// GIL released: takes the GIL, runs Python's signal handlers, and throws their exception
/// (KeyboardInterrupt), which stops the workers (studies/parallel_map.hpp).
inline void CheckPythonSignals(std::size_t /*done*/, std::size_t /*total*/) {
  const py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
}

}  // namespace coldgas::python
