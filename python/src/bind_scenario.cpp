// Scenario specs for Python: the reader with --set overrides (the same paths, checks and messages as the CLI),
// the resolved YAML, a dict and the field tree walked from the one field list (scenario/spec_fields.hpp),
// validation and the gain certificates.
#include <pybind11/stl.h>

#include <optional>
#include <string>

#include "bindings.hpp"
#include "tentacle/control/check_gains.hpp"
#include "tentacle/io/certificate_report.hpp"
#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/scenario/enum_names.hpp"
#include "tentacle/scenario/spec_fields.hpp"
#include "tentacle/scenario/validate.hpp"

namespace tentacle::python {

py::list problems_list(const std::vector<Diagnostic>& items) {
  py::list out;
  for (const Diagnostic& d : items) out.append(py::make_tuple(d.field, d.value, d.rule));
  return out;
}

void raise_scenario_error(const Diagnostics& d, const std::string& context) {
  py::object cls = py::module_::import("tentacle._errors").attr("ScenarioError");
  std::string text = context.empty() ? std::string() : context + ":\n";
  text += d.to_string();
  py::object err = cls(text, problems_list(d.items()), problems_list(d.warnings()));
  PyErr_SetObject(cls.ptr(), err.ptr());
  throw py::error_already_set();
}

namespace {

// spec -> nested dict: the same values as to_yaml writes (enums by name, Channels as [theta, q])
class DictWriter {
 public:
  explicit DictWriter(py::dict& d) : d_(d) {}
  template <class T>
  void value(std::string_view key, const T& x) {
    if constexpr (NamedEnum<T>)
      d_[py::str(std::string(key))] = std::string(enum_name(x));
    else if constexpr (std::is_same_v<T, Channels>)
      d_[py::str(std::string(key))] = py::list(py::make_tuple(x[0], x[1]));
    else
      d_[py::str(std::string(key))] = py::cast(x);
  }
  template <class S>
  void section(std::string_view key, const S& sub) {
    py::dict child;
    DictWriter w(child);
    describe(w, sub);
    d_[py::str(std::string(key))] = child;
  }
  template <class S>
  void list(std::string_view key, const std::vector<S>& items) {
    py::list l;
    for (const S& item : items) {
      py::dict child;
      DictWriter w(child);
      describe(w, item);
      l.append(child);
    }
    d_[py::str(std::string(key))] = l;
  }

 private:
  py::dict& d_;
};

// the field tree: {key: kind} with kind a type name ("float", "int", "uint", "bool", "str", "channels",
// "floats", "ints", "enum:a|b|c"), a dict (a section) or a one-element list [dict] (a list of sections)
class FieldTree {
 public:
  explicit FieldTree(py::dict& d) : d_(d) {}
  template <class T>
  void value(std::string_view key, const T&) {
    d_[py::str(std::string(key))] = kind<T>();
  }
  template <class S>
  void section(std::string_view key, const S& sub) {
    py::dict child;
    FieldTree w(child);
    describe(w, sub);
    d_[py::str(std::string(key))] = child;
  }
  template <class S>
  void list(std::string_view key, const std::vector<S>&) {
    py::dict child;
    FieldTree w(child);
    const S item{};
    describe(w, item);
    py::list l;
    l.append(child);
    d_[py::str(std::string(key))] = l;
  }

 private:
  template <class T>
  static std::string kind() {
    if constexpr (NamedEnum<T>) {
      std::string s = "enum:";
      bool first = true;
      for (const auto& e : EnumNames<T>::table) {
        if (!first) s += "|";
        s += e.second;
        first = false;
      }
      return s;
    } else if constexpr (std::is_same_v<T, double>) {
      return "float";
    } else if constexpr (std::is_same_v<T, int>) {
      return "int";
    } else if constexpr (std::is_same_v<T, unsigned long long>) {
      return "uint";
    } else if constexpr (std::is_same_v<T, bool>) {
      return "bool";
    } else if constexpr (std::is_same_v<T, std::string>) {
      return "str";
    } else if constexpr (std::is_same_v<T, Channels>) {
      return "channels";
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
      return "floats";
    } else if constexpr (std::is_same_v<T, std::vector<int>>) {
      return "ints";
    } else {
      static_assert(sizeof(T) == 0, "a field type the Python field tree does not know");
    }
  }
  py::dict& d_;
};

py::tuple parsed(const ScenarioSpec& s, const Diagnostics& d) {
  return py::make_tuple(s, problems_list(d.items()));
}

}  // namespace

void bind_scenario(py::module_& m) {
  py::class_<ScenarioSpec>(m, "Spec", "A parsed scenario (internal: tentacle.Scenario wraps it)")
      .def(py::init<>())
      .def("__eq__", [](const ScenarioSpec& a, const ScenarioSpec& b) { return to_yaml(a) == to_yaml(b); });

  m.def(
      "parse",
      [](const std::string& text, const std::vector<std::string>& overrides) {
        Diagnostics d;
        ScenarioSpec s = parse_scenario(text, overrides, d);
        return parsed(s, d);
      },
      py::arg("text"), py::arg("overrides") = std::vector<std::string>{},
      "YAML text with --set overrides -> (Spec, [(field, value, rule)]) (io/scenario_yaml.hpp)");
  m.def(
      "load",
      [](const std::string& path, const std::vector<std::string>& overrides) {
        Diagnostics d;
        ScenarioSpec s = load_scenario_file(path, overrides, d);
        return parsed(s, d);
      },
      py::arg("path"), py::arg("overrides") = std::vector<std::string>{});
  m.def("default_yaml", [] { return default_scenario_yaml(); }, "The embedded default scenario's text (Sequence 1)");
  m.def("to_yaml", [](const ScenarioSpec& s) { return to_yaml(s); }, "The resolved scenario (resolved.yaml)");
  m.def("to_dict", [](const ScenarioSpec& s) {
    py::dict d;
    DictWriter w(d);
    describe(w, s);
    return d;
  });
  m.def("fields", [] {
    py::dict d;
    FieldTree w(d);
    const ScenarioSpec s;
    describe(w, s);
    return d;
  });
  m.def(
      "validate",
      [](const ScenarioSpec& s, bool external_ok) {
        ValidateOptions o;
        o.external_controllers = external_ok;
        const Diagnostics d = validate(s, o);
        return py::make_tuple(problems_list(d.items()), problems_list(d.warnings()));
      },
      py::arg("spec"), py::arg("external_controllers") = true);
  m.def(
      "check_gains",
      [](const ScenarioSpec& s, std::optional<double> gamma) {
        if (gamma && !(*gamma > 0))
          throw py::value_error("gamma = " + format_number(*gamma) + ": must be > 0 (a decay rate, 1/s)");
        try {
          const CheckGainsResult r = check_gains(s, gamma);
          return py::make_tuple(certificate_to_json(r), check_gains_exit_status(r));
        } catch (const InputError& e) {
          raise_scenario_error(e.diagnostics(), "check_gains");
        }
      },
      py::arg("spec"), py::arg("gamma") = py::none(),
      "The check-gains --json report (io/certificate_report.hpp) and its exit status");
}

}  // namespace tentacle::python
