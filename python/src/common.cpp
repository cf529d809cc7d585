#include "common.hpp"

namespace asvp_py {

std::string describe_value(py::handle value) {
  std::string r = py::repr(value);
  if (r.size() > 60) r = r.substr(0, 57) + "...";
  const std::string tname = py::str(py::type::handle_of(value).attr("__name__"));
  return tname + " " + r;
}

void raise_field_type_error(const char* owner, const char* field, const std::string& expected,
                            py::handle value) {
  throw py::type_error(std::string(owner) + "." + field + ": expected " + expected + ", got " +
                       describe_value(value));
}

py::array readonly(py::array a) {
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

py::array_t<double> readonly_array(const std::vector<double>& values) {
  py::array_t<double> a(static_cast<py::ssize_t>(values.size()));
  auto w = a.mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < w.shape(0); ++i) w(i) = values[static_cast<std::size_t>(i)];
  readonly(a);
  return a;
}

}  // namespace asvp_py
