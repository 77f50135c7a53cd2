#pragma once
// The problem the CLI tests give their test simulators: variables x and w in
// [0, 1], QoIs y and z (the simulators answer y = 2 x, z = x^2), and y <= 1.5.
#include <string>

#include <fmt/format.h>

namespace solspace::test {

// `command` is the [model] command line; `model_keys` more lines of [model];
// `rest` anything after the requirement (a [workflow]).
inline std::string command_problem_toml(const std::string& name, const std::string& command, const std::string& model_keys,
                                        const std::string& rest) {
  return fmt::format(R"toml([problem]
name = "{}"
[model]
type = "command"
command = "{}"
{}
[[variable]]
name = "x"
lower = 0.0
upper = 1.0
reference = 0.5
[[variable]]
name = "w"
lower = 0.0
upper = 1.0
reference = 0.5
[[qoi]]
name = "y"
[[qoi]]
name = "z"
[[requirement]]
qoi = "y"
max = 1.5
{}
)toml",
                     name, command, model_keys, rest);
}

}  // namespace solspace::test
