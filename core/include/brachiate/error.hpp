#pragma once
// Typed errors. Every message names what is wrong and, where it can, what to do.
#include <stdexcept>
#include <string>

namespace brachiate {

// Base of every error the library throws on bad input.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A scene (file or in-memory value) that breaks the format's rules. The message names the
// place: "scene.json: handholds[12].position[2] is NaN".
class SceneError : public Error {
 public:
  using Error::Error;
};

// A file that cannot be read or written (missing, unreadable, disk full).
class IoError : public Error {
 public:
  using Error::Error;
};

// An argument out of its range (a negative cell size, an unknown handhold id).
class InvalidArgument : public Error {
 public:
  using Error::Error;
};

}  // namespace brachiate
