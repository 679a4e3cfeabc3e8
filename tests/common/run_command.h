// A shell command run by a test: its combined stdout and stderr, and its exit status.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace test_support {

struct CommandOutput {
  std::string text;
  int status = -1;  // the exit code; -1 when the command did not exit normally
};

inline CommandOutput run_command(const std::string& command) {
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  CommandOutput o;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) o.text.append(buf, n);
  const int st = ::pclose(p);
  o.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return o;
}

}  // namespace test_support
