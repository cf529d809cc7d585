"""python/tools/gen_docstrings.py: which comment belongs to which declaration."""

import json
import subprocess

from conftest import PYTHON, SOURCE_DIR

TOOL = SOURCE_DIR / "python" / "tools" / "gen_docstrings.py"

HEADER = r'''#pragma once
/// @file sample.hpp
/// File comment: belongs to nothing.

#include <vector>

namespace asvp::demo {

/// How it ends.
enum class Mode : int {
  kFast = 0,  ///< Quickly.
  kSlow = 1,  ///< Slowly, over two
              ///< lines.
};

/// A box.
/// @note Two lines of lead.
struct Box {
  double lo = 0.0, hi = 1.0; ///< Both ends [m].
  std::vector<double> knots{0.0, 0.5}; ///< Knots [s].
  /// Leading comment of a member.
  int count = 3;
  double values[4] = {0, 0, 0, 0}; ///< An array.
  [[nodiscard]] constexpr double length() const { return hi - lo; } ///< hi - lo [m].
  /// @pre x >= 0.
  [[nodiscard]] double scaled(double x) const;
private:
  int hidden_ = 0;
};

/// Free function.
[[nodiscard]] Box make_box(const std::vector<double>& v = {}, int n = 2);

/// An alias.
using Boxes = std::vector<Box>;

template <class T>
class Holder {
public:
  explicit Holder(T v) : v_(v) {}  ///< Wraps v.
  /// The value.
  [[nodiscard]] const T& value() const { return v_; }
private:
  T v_;
};

}  // namespace asvp::demo
'''


def generate(tmp_path):
    header = tmp_path / "sample.hpp"
    header.write_text(HEADER)
    out = tmp_path / "docs.json"
    subprocess.run([PYTHON, str(TOOL), "--json", str(out), str(header)], check=True)
    return json.loads(out.read_text())


def test_comments_are_attached_to_their_declarations(tmp_path):
    docs = generate(tmp_path)
    assert docs["demo.Mode"] == "How it ends."
    assert docs["demo.Mode.kFast"] == "Quickly."
    assert docs["demo.Mode.kSlow"] == "Slowly, over two lines."
    assert docs["demo.Box"] == "A box.\nNote: Two lines of lead."
    assert docs["demo.Box.lo"] == docs["demo.Box.hi"] == "Both ends [m]."
    assert docs["demo.Box.knots"] == "Knots [s]."
    assert docs["demo.Box.count"] == "Leading comment of a member."
    assert docs["demo.Box.values"] == "An array."
    assert docs["demo.Box.length"] == "hi - lo [m]."
    assert docs["demo.Box.scaled"] == "Precondition: x >= 0."
    assert docs["demo.make_box"] == "Free function."
    assert docs["demo.Boxes"] == "An alias."
    assert docs["demo.Holder.Holder"] == "Wraps v."
    assert docs["demo.Holder.value"] == "The value."
    assert not any("File comment" in v for v in docs.values())
    assert "demo.Box.hidden_" not in docs


def test_header_output_is_valid_cpp_string_constants(tmp_path):
    header = tmp_path / "sample.hpp"
    header.write_text(HEADER.replace("Quickly.", 'Quickly "quoted" \\ back.'))
    out = tmp_path / "docs.hpp"
    subprocess.run([PYTHON, str(TOOL), str(out), str(header)], check=True)
    text = out.read_text()
    assert 'inline constexpr const char demo__Mode__kFast[] = "Quickly \\"quoted\\" \\\\ back.";' in text
    assert 'inline constexpr const char demo__Box[] = "A box.\\nNote: Two lines of lead.";' in text


def test_real_headers_cover_the_bound_api(tmp_path):
    out = tmp_path / "all.json"
    headers = sorted(str(p) for p in (SOURCE_DIR / "include" / "asvp").rglob("*.hpp"))
    subprocess.run([PYTHON, str(TOOL), "--json", str(out), *headers], check=True)
    docs = json.loads(out.read_text())
    for key in ("PlannerParams.v_max", "Status.kSuccess", "Behavior.kLeft", "Planner.plan", "Trajectory.sample",
                "data.Snapshot.s_offset", "sim.SimConfig.lanes", "eval.ClosedLoopConfig.minutes"):
        assert docs.get(key), key
