// Errors a user can cause (bad scenario, bad file) and errors the run itself raises (instability).
// Programmer bugs are asserts, not exceptions.
#pragma once

#include <stdexcept>
#include <string>

namespace regolith {

// A problem with user input: names the file, the key and the offending value.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, const std::string& key, const std::string& value,
             const std::string& what)
      : std::runtime_error(format(file, key, value, what)), file_(file), key_(key) {}
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }

 private:
  static std::string format(const std::string& file, const std::string& key,
                            const std::string& value, const std::string& what) {
    std::string s = file.empty() ? std::string("input") : file;
    if (!key.empty()) s += ": key '" + key + "'";
    if (!value.empty()) s += " = " + value;
    return s + ": " + what;
  }
  std::string file_, key_;
};

// The simulation became unphysical (NaN, runaway overlap). The last good checkpoint is kept.
class InstabilityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Thrown where a run cannot stop at a step boundary of its own (while the bed settles), after
// a SIGINT or SIGTERM (app/interrupt.hpp). `saved`: where the settling bed's state went, so
// that the same command resumes it (empty: nothing was saved).
struct Interrupted {
  int signal;
  std::string saved;
};

}  // namespace regolith
