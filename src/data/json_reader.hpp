#pragma once
// Strict, non-throwing access to the members of a JSON object, for the snapshot reader.
// Every accessor records the first error with the full path of the field ("agents[2].speed")
// and returns false; later accessors on a failed reader do nothing.

#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace asvp::data::detail {

using Json = nlohmann::ordered_json;

/// Short description of a JSON value's type and (for scalars) its value, for error messages.
inline std::string describe_json(const Json& v) {
  switch (v.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::boolean: return std::string("boolean ") + (v.get<bool>() ? "true" : "false");
    case Json::value_t::string: {
      std::string s = v.get<std::string>();
      if (s.size() > 40) s = s.substr(0, 40) + "...";
      return "string \"" + s + "\"";
    }
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float: return "number " + v.dump();
    case Json::value_t::object: return "an object";
    case Json::value_t::array: return "an array";
    default: return "an unsupported value";
  }
}

/// Joins a path and a key: "ego" + "speed" -> "ego.speed"; "" + "road" -> "road".
inline std::string join_path(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

/// Where the parser is inside a document, for errors nlohmann::json reports without a field
/// (number overflow) and for what it accepts silently (the same key twice in an object: the
/// reader's rule is that nothing passes silently).
class PathTracker {
 public:
  /// The parser callback (always keeps the value; the first duplicate key is remembered).
  /// Frames keep only their own key / index, so deep nesting costs memory linear in depth.
  bool on_event(int /*depth*/, Json::parse_event_t event, const Json& parsed) {
    using E = Json::parse_event_t;
    switch (event) {
      case E::object_start:
      case E::array_start:
        // In an array, a nested container starts the next element.
        if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
        frames_.push_back({event == E::array_start, -1, {}, {}});
        break;
      case E::object_end:
      case E::array_end:
        if (!frames_.empty()) frames_.pop_back();
        break;
      case E::key:
        if (!frames_.empty() && parsed.is_string()) {
          Frame& f = frames_.back();
          f.key = parsed.get<std::string>();
          if (!f.keys.insert(f.key).second && !duplicate_)
            duplicate_ = path(false) + ": the key appears twice in the same object";
        }
        break;
      case E::value:
        if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
        break;
    }
    return true;
  }
  /// Path of the value being read now ("ego.speed", "agents[3]"), "" at the top.
  [[nodiscard]] std::string pending_path() const { return path(true); }
  [[nodiscard]] const std::optional<std::string>& duplicate() const { return duplicate_; }

 private:
  struct Frame {
    bool array = false;
    long index = -1;             ///< Elements started so far - 1 (arrays).
    std::string key;             ///< Last key read (objects).
    std::set<std::string> keys;  ///< Keys read (objects).
  };
  /// The path down to the current member of the innermost container; `pending`: the element
  /// of the innermost array that is being read (not yet counted).
  [[nodiscard]] std::string path(bool pending) const {
    std::string out;
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      const Frame& f = frames_[i];
      const bool last = i + 1 == frames_.size();
      if (f.array) {
        // Appended piece by piece: g++ 12 reports a false -Wrestrict on "[" + to_string(..).
        out += '[';
        out += std::to_string(f.index + (last && pending ? 1 : 0));
        out += ']';
      } else if (!f.key.empty())
        out = join_path(out, f.key);
    }
    return out;
  }
  std::vector<Frame> frames_;
  std::optional<std::string> duplicate_;
};

/// First error of a whole read; shared by the readers of nested objects.
struct ErrorSink {
  std::optional<std::string> message;
  bool failed() const { return message.has_value(); }
  bool fail(std::string m) {
    if (!message) message = std::move(m);
    return false;
  }
};

/// Reads a number (finite double) from a JSON value.
inline bool read_number(const Json& v, const std::string& path, double& out, ErrorSink& sink) {
  if (!v.is_number())
    return sink.fail(path + ": expected a number, got " + describe_json(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) return sink.fail(path + ": expected a finite number, got " + v.dump());
  out = x;
  return true;
}

/// Reads a whole number (an integer, or a float with an integral value) that fits an int.
inline bool read_int(const Json& v, const std::string& path, int& out, ErrorSink& sink) {
  if (!v.is_number())
    return sink.fail(path + ": expected an integer, got " + describe_json(v));
  const double x = v.get<double>();
  if (!std::isfinite(x) || std::floor(x) != x || x < -2147483648.0 || x > 2147483647.0)
    return sink.fail(path + ": expected an integer, got " + v.dump());
  out = static_cast<int>(x);
  return true;
}

/// The members of one JSON object, read one by one; finish() reports members nobody read.
class ObjectReader {
public:
  /// `v` must outlive the reader. A non-object records an error.
  ObjectReader(const Json& v, std::string path, ErrorSink& sink)
      : obj_(v), path_(std::move(path)), sink_(sink) {
    if (!v.is_object()) {
      ok_ = false;
      sink_.fail((path_.empty() ? std::string("document") : path_) + ": expected an object, got " +
                 describe_json(v));
    }
  }

  bool ok() const { return ok_ && !sink_.failed(); }
  const std::string& path() const { return path_; }
  std::string field(std::string_view key) const { return join_path(path_, key); }

  /// True when the member exists (and marks it as known).
  bool has(std::string_view key) {
    if (!ok()) return false;
    known_.insert(std::string(key));
    return obj_.contains(std::string(key));
  }

  /// The member, or nullptr when absent; with `required` a missing member is an error.
  const Json* get(std::string_view key, bool required) {
    if (!ok()) return nullptr;
    known_.insert(std::string(key));
    auto it = obj_.find(std::string(key));
    if (it == obj_.end()) {
      if (required) sink_.fail(field(key) + ": missing (required)");
      return nullptr;
    }
    return &*it;
  }

  /// Optional number: leaves `out` unchanged when absent. Returns false only on error.
  bool number(std::string_view key, double& out, bool required = false) {
    const Json* v = get(key, required);
    if (!v) return ok();
    return read_number(*v, field(key), out, sink_);
  }
  bool integer(std::string_view key, int& out, bool required = false) {
    const Json* v = get(key, required);
    if (!v) return ok();
    return read_int(*v, field(key), out, sink_);
  }
  bool optional_number(std::string_view key, std::optional<double>& out) {
    const Json* v = get(key, false);
    if (!v) return ok();
    double x = 0.0;
    if (!read_number(*v, field(key), x, sink_)) return false;
    out = x;
    return true;
  }
  bool optional_integer(std::string_view key, std::optional<int>& out) {
    const Json* v = get(key, false);
    if (!v) return ok();
    int x = 0;
    if (!read_int(*v, field(key), x, sink_)) return false;
    out = x;
    return true;
  }
  bool string(std::string_view key, std::string& out, bool required = false) {
    const Json* v = get(key, required);
    if (!v) return ok();
    if (!v->is_string())
      return sink_.fail(field(key) + ": expected a string, got " + describe_json(*v));
    out = v->get<std::string>();
    return true;
  }

  /// Error for every member that no accessor asked about (typos are errors, not ignored).
  bool finish() {
    if (!ok()) return false;
    for (auto it = obj_.begin(); it != obj_.end(); ++it) {
      if (known_.count(it.key()) == 0) {
        return sink_.fail(field(it.key()) + ": unknown key" +
                          (expected_.empty() ? std::string() : " (expected one of: " + expected_ + ")"));
      }
    }
    return true;
  }

  /// Adds a human hint listing the accepted keys to unknown-key errors.
  void set_expected_keys(std::string keys) { expected_ = std::move(keys); }

  ErrorSink& sink() { return sink_; }

private:
  const Json& obj_;
  std::string path_;
  ErrorSink& sink_;
  bool ok_ = true;
  std::set<std::string> known_;
  std::string expected_;
};

}  // namespace asvp::data::detail
