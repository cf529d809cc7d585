/// @file data.cpp
/// asvp.data: JSON snapshots, result JSON, parameters by name, built-in examples, named methods,
/// and the recorded-data readers (CommonRoad, NGSIM, highD, CitySim, the I-80 car-following
/// pairs). Every C++ Expected error becomes asvp.data.DataError (a ValueError) with the C++
/// message.

#include "common.hpp"

#ifdef ASVP_PY_WITH_DATA

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "asvp/data/citysim.hpp"
#include "asvp/data/commonroad.hpp"
#include "asvp/data/examples.hpp"
#include "asvp/data/highd.hpp"
#include "asvp/data/i80_pairs.hpp"
#include "asvp/data/methods.hpp"
#include "asvp/data/ngsim.hpp"
#include "asvp/data/params_io.hpp"
#include "asvp/data/result_json.hpp"
#include "asvp/data/snapshot.hpp"

namespace asvp_py {

using namespace asvp;
using namespace asvp::data;

namespace {

#define ASVP_RW(cls, field) rw(#field, &cls::field, doc::data__##cls##__##field)
#define ASVP_RO(cls, field) ro(#field, &cls::field, doc::data__##cls##__##field)

PyObject* g_data_error = nullptr;

template <class T>
T unwrap(Expected<T>&& e) {
  if (!e) {
    PyErr_SetString(g_data_error, e.error().message.c_str());
    throw py::error_already_set();
  }
  return std::move(e).value();
}

/// str, bytes or os.PathLike -> path string.
std::string path_of(py::handle path) {
  return py::str(py::module_::import("os").attr("fsdecode")(path));
}

/// The states of a recorded vehicle column by column.
py::dict recorded_arrays(const RecordedVehicle& v) {
  const auto n = static_cast<py::ssize_t>(v.states.size());
  py::array_t<int> step(n);
  py::array_t<double> x(n), y(n), orientation(n), velocity(n), acceleration(n);
  for (py::ssize_t i = 0; i < n; ++i) {
    const RecordedState& s = v.states[static_cast<std::size_t>(i)];
    step.mutable_at(i) = s.step;
    x.mutable_at(i) = s.x;
    y.mutable_at(i) = s.y;
    orientation.mutable_at(i) = s.orientation;
    velocity.mutable_at(i) = s.velocity;
    acceleration.mutable_at(i) = s.acceleration.value_or(std::numeric_limits<double>::quiet_NaN());
  }
  py::dict out;
  out["step"] = step;
  out["x"] = x;
  out["y"] = y;
  out["orientation"] = orientation;
  out["velocity"] = velocity;
  out["acceleration"] = acceleration;
  return out;
}

/// The samples of a car-following pair column by column.
py::dict pair_arrays(const CarFollowingPair& p) {
  const auto n = static_cast<py::ssize_t>(p.samples.size());
  py::array_t<int> frame(n), lane(n);
  py::array_t<double> time(n), fx(n), fy(n), fv(n), fa(n), sh(n), th(n), ly(n), lv(n), la(n);
  for (py::ssize_t i = 0; i < n; ++i) {
    const CarFollowingSample& s = p.samples[static_cast<std::size_t>(i)];
    frame.mutable_at(i) = s.frame;
    lane.mutable_at(i) = s.lane;
    time.mutable_at(i) = s.time;
    fx.mutable_at(i) = s.follower_x;
    fy.mutable_at(i) = s.follower_y;
    fv.mutable_at(i) = s.follower_speed;
    fa.mutable_at(i) = s.follower_accel;
    sh.mutable_at(i) = s.space_headway;
    th.mutable_at(i) = s.time_headway;
    ly.mutable_at(i) = s.leader_y;
    lv.mutable_at(i) = s.leader_speed;
    la.mutable_at(i) = s.leader_accel;
  }
  py::dict out;
  out["time"] = time;
  out["frame"] = frame;
  out["follower_x"] = fx;
  out["follower_y"] = fy;
  out["follower_speed"] = fv;
  out["follower_accel"] = fa;
  out["lane"] = lane;
  out["space_headway"] = sh;
  out["time_headway"] = th;
  out["leader_y"] = ly;
  out["leader_speed"] = lv;
  out["leader_accel"] = la;
  return out;
}

void bind_snapshot(py::module_& m) {
  Struct<Snapshot>(m, "Snapshot", doc::data__Snapshot)
      .ASVP_RW(Snapshot, input)
      .ASVP_RW(Snapshot, params)
      .ASVP_RW(Snapshot, s_offset)
      .ASVP_RW(Snapshot, straight)
      .ASVP_RW(Snapshot, lane_count)
      .ASVP_RW(Snapshot, lane_width)
      .ASVP_RW(Snapshot, name)
      .ASVP_RW(Snapshot, description)
      .done(true, false)
      .def("__repr__", [](const Snapshot& s) {
        return "Snapshot(name=" + std::string(py::repr(py::str(s.name))) + ", lanes=" +
               std::to_string(s.input.road.lanes.size()) + ", agents=" + std::to_string(s.input.agents.size()) +
               ", s_offset=" + std::string(py::repr(py::float_(s.s_offset))) + ")";
      });

  m.def(
      "parse_snapshot",
      [](const std::string& text, const PlannerParams& base) { return unwrap(parse_snapshot(text, base)); },
      py::arg("text"), py::arg("base") = PlannerParams(),
      (std::string(doc::data__parse_snapshot) + "\nRaises DataError with that message.").c_str());
  m.def(
      "load_snapshot",
      [](py::handle path, const PlannerParams& base) { return unwrap(load_snapshot(path_of(path), base)); },
      py::arg("path"), py::arg("base") = PlannerParams(),
      (std::string(doc::data__load_snapshot) + "\nRaises DataError with that message.").c_str());
  m.def("snapshot_to_json", &snapshot_to_json, py::arg("input"), py::arg("params") = PlannerParams(),
        py::arg("indent") = 2, doc::data__snapshot_to_json);

  Struct<ResultJsonOptions>(m, "ResultJsonOptions", doc::data__ResultJsonOptions)
      .ASVP_RW(ResultJsonOptions, s_offset)
      .ASVP_RW(ResultJsonOptions, sample_dt)
      .ASVP_RW(ResultJsonOptions, include_voxels)
      .ASVP_RW(ResultJsonOptions, include_corridor)
      .ASVP_RW(ResultJsonOptions, indent)
      .done(true);
  m.def("result_to_json", &result_to_json, py::arg("result"), py::arg("options") = ResultJsonOptions(),
        doc::data__result_to_json);

  m.def("example_names", &example_names, doc::data__example_names);
  m.def(
      "example_json", [](const std::string& name) { return unwrap(example_json(name)); }, py::arg("name"),
      doc::data__example_json);
  m.def(
      "example_snapshot",
      [](const std::string& name, const PlannerParams& base) { return unwrap(example_snapshot(name, base)); },
      py::arg("name"), py::arg("base") = PlannerParams(), doc::data__example_snapshot);
  m.def("example_file_name", &example_file_name, py::arg("name"), doc::data__example_file_name);
}

void bind_params_io(py::module_& m) {
  py::enum_<ParamKind>(m, "ParamKind", py::arithmetic(), doc::data__ParamKind)
      .value("NUMBER", ParamKind::kNumber, doc::data__ParamKind__kNumber)
      .value("INTEGER", ParamKind::kInteger, doc::data__ParamKind__kInteger)
      .value("BOOL", ParamKind::kBool, doc::data__ParamKind__kBool)
      .value("NUMBER_LIST", ParamKind::kNumberList, doc::data__ParamKind__kNumberList)
      .value("ENUM", ParamKind::kEnum, doc::data__ParamKind__kEnum);
  Struct<ParamInfo>(m, "ParamInfo", doc::data__ParamInfo)
      .ASVP_RO(ParamInfo, name)
      .ro("kind", &ParamInfo::kind, "The kind of value the parameter takes.")
      .ASVP_RO(ParamInfo, choices)
      .done(false);
  m.def("param_fields", &param_fields, doc::data__param_fields);
  m.def(
      "set_param",
      [](PlannerParams& params, const std::string& name, const std::string& value_text) {
        unwrap(set_param(params, name, value_text));
      },
      py::arg("params"), py::arg("name"), py::arg("value_text"),
      (std::string(doc::data__set_param) + "\nModifies `params` in place; raises DataError on error.").c_str());
  m.def(
      "set_param_assignment",
      [](PlannerParams& params, const std::string& assignment) {
        unwrap(set_param_assignment(params, assignment));
      },
      py::arg("params"), py::arg("assignment"), doc::data__set_param_assignment);
  m.def(
      "get_param",
      [](const PlannerParams& params, const std::string& name) { return unwrap(get_param(params, name)); },
      py::arg("params"), py::arg("name"), doc::data__get_param);
}

void bind_commonroad(py::module_& m) {
  Struct<Lanelet>(m, "Lanelet", doc::data__Lanelet)
      .ro("id", &Lanelet::id, "Lanelet id.")
      .ASVP_RO(Lanelet, left)
      .ASVP_RO(Lanelet, right)
      .ASVP_RO(Lanelet, predecessors)
      .ASVP_RO(Lanelet, successors)
      .ASVP_RO(Lanelet, adjacent_left)
      .ASVP_RO(Lanelet, adjacent_right)
      .ASVP_RO(Lanelet, adjacent_left_same)
      .ASVP_RO(Lanelet, adjacent_right_same)
      .done(false, false)
      .def("__repr__", [](const Lanelet& l) { return "Lanelet(id=" + std::to_string(l.id) + ")"; });
  Struct<RecordedState>(m, "RecordedState", doc::data__RecordedState)
      .ASVP_RO(RecordedState, step)
      .ASVP_RO(RecordedState, x)
      .ASVP_RO(RecordedState, y)
      .ASVP_RO(RecordedState, orientation)
      .ASVP_RO(RecordedState, velocity)
      .ASVP_RO(RecordedState, acceleration)
      .done(false);
  Struct<RecordedVehicle>(m, "RecordedVehicle", doc::data__RecordedVehicle)
      .ro("id", &RecordedVehicle::id, "dynamicObstacle id.")
      .ASVP_RO(RecordedVehicle, type)
      .ASVP_RO(RecordedVehicle, length)
      .ASVP_RO(RecordedVehicle, width)
      .ASVP_RO(RecordedVehicle, states)
      .def(
          "state_at",
          [](py::object self, int step) -> py::object {
            const RecordedState* s = self.cast<const RecordedVehicle&>().state_at(step);
            if (s == nullptr) return py::none();
            return py::cast(s, py::return_value_policy::reference_internal, self);
          },
          py::arg("step"), "The state at `step`, or None when the vehicle is not recorded then.")
      .def("as_arrays", &recorded_arrays,
           "The recorded states as a dict of numpy arrays, one entry per state: step (int), x, y [m], "
           "orientation [rad], velocity [m/s], acceleration [m/s^2] (float64; NaN where the file has none).")
      .done(false, false)
      .def("__repr__", [](const RecordedVehicle& v) {
        return "RecordedVehicle(id=" + std::to_string(v.id) + ", type=" + std::string(py::repr(py::str(v.type))) +
               ", states=" + std::to_string(v.states.size()) + ")";
      });
  Struct<PlanningProblemState>(m, "PlanningProblemState", doc::data__PlanningProblemState)
      .ASVP_RO(PlanningProblemState, id)
      .ASVP_RO(PlanningProblemState, step)
      .ASVP_RO(PlanningProblemState, x)
      .ASVP_RO(PlanningProblemState, y)
      .ASVP_RO(PlanningProblemState, orientation)
      .ASVP_RO(PlanningProblemState, velocity)
      .ASVP_RO(PlanningProblemState, acceleration)
      .ASVP_RO(PlanningProblemState, yaw_rate)
      .ASVP_RO(PlanningProblemState, goal_lanelets)
      .ASVP_RO(PlanningProblemState, goal_centre)
      .done(false);
  Struct<RecordedScene>(m, "RecordedScene", doc::data__RecordedScene)
      .ASVP_RO(RecordedScene, dt)
      .ASVP_RO(RecordedScene, road)
      .ASVP_RO(RecordedScene, vehicles)
      .ASVP_RO(RecordedScene, problem)
      .ASVP_RO(RecordedScene, benchmark_id)
      .ASVP_RO(RecordedScene, version)
      .ASVP_RO(RecordedScene, lanelets)
      .ASVP_RO(RecordedScene, lane_lanelets)
      .def("step_range", &RecordedScene::step_range, doc::data__RecordedScene__step_range)
      .def("lane_of_lanelet", &RecordedScene::lane_of_lanelet, py::arg("lanelet_id"),
           doc::data__RecordedScene__lane_of_lanelet)
      .done(false, false)
      .def("__repr__", [](const RecordedScene& s) {
        return "RecordedScene(benchmark_id=" + std::string(py::repr(py::str(s.benchmark_id))) +
               ", lanes=" + std::to_string(s.road.lanes.size()) + ", vehicles=" + std::to_string(s.vehicles.size()) +
               ")";
      });

  Struct<LaneSmoothing>(m, "LaneSmoothing", doc::data__LaneSmoothing)
      .ASVP_RW(LaneSmoothing, enabled)
      .ASVP_RW(LaneSmoothing, step)
      .ASVP_RW(LaneSmoothing, half_window)
      .done(true);
  Struct<CommonRoadOptions>(m, "CommonRoadOptions", doc::data__CommonRoadOptions)
      .ASVP_RW(CommonRoadOptions, smoothing)
      .done(true);
  m.def(
      "smooth_road",
      [](const Road& road, const LaneSmoothing& smoothing) {
        if (smoothing.enabled && (!(smoothing.step > 0.0) || !(smoothing.half_window >= 0.0)))
          throw py::value_error("smooth_road: needs step > 0 and half_window >= 0");
        return smooth_road(road, smoothing);
      },
      py::arg("road"), py::arg("smoothing") = LaneSmoothing(), doc::data__smooth_road);
  m.def(
      "parse_commonroad",
      [](const std::string& xml, const std::string& origin, const CommonRoadOptions& options) {
        return unwrap(parse_commonroad(xml, origin, options));
      },
      py::arg("xml"), py::arg("origin") = "xml", py::arg("options") = CommonRoadOptions(),
      doc::data__parse_commonroad);
  m.def(
      "load_commonroad",
      [](py::handle path, const CommonRoadOptions& options) { return unwrap(load_commonroad(path_of(path), options)); },
      py::arg("path"), py::arg("options") = CommonRoadOptions(), doc::data__load_commonroad);

  Struct<SnapshotOptions>(m, "SnapshotOptions", doc::data__SnapshotOptions)
      .ASVP_RW(SnapshotOptions, ego_vehicle)
      .ASVP_RW(SnapshotOptions, desired_lane_from_goal)
      .done(true);
  m.def(
      "snapshot_at",
      [](const RecordedScene& scene, int step, const SnapshotOptions& options, const PlannerParams& base) {
        return unwrap(snapshot_at(scene, step, options, base));
      },
      py::arg("scene"), py::arg("step"), py::arg("options") = SnapshotOptions(), py::arg("base") = PlannerParams(),
      doc::data__snapshot_at);
}

void bind_recorded_readers(py::module_& m) {
  Struct<NgsimOptions>(m, "NgsimOptions", doc::data__NgsimOptions)
      .ASVP_RW(NgsimOptions, lane_width)
      .ASVP_RW(NgsimOptions, heading_window)
      .ASVP_RW(NgsimOptions, location)
      .ASVP_RW(NgsimOptions, lane_ids)
      .ASVP_RW(NgsimOptions, first_frame)
      .ASVP_RW(NgsimOptions, last_frame)
      .done(true);
  m.def(
      "parse_ngsim",
      [](const std::string& text, const std::string& origin, const NgsimOptions& options) {
        return unwrap(parse_ngsim(text, origin, options));
      },
      py::arg("text"), py::arg("origin") = "ngsim", py::arg("options") = NgsimOptions(), doc::data__parse_ngsim);
  m.def(
      "load_ngsim",
      [](py::handle path, const NgsimOptions& options) { return unwrap(load_ngsim(path_of(path), options)); },
      py::arg("path"), py::arg("options") = NgsimOptions(), doc::data__load_ngsim);

  Struct<HighdOptions>(m, "HighdOptions", doc::data__HighdOptions)
      .ASVP_RW(HighdOptions, min_heading_speed)
      .ASVP_RW(HighdOptions, margin)
      .done(true);
  m.def(
      "parse_highd",
      [](const std::string& tracks, const std::string& recording_meta, const std::string& tracks_meta,
         const std::string& origin, const HighdOptions& options) {
        return unwrap(parse_highd(tracks, recording_meta, tracks_meta, origin, options));
      },
      py::arg("tracks"), py::arg("recording_meta"), py::arg("tracks_meta"), py::arg("origin") = "highd",
      py::arg("options") = HighdOptions(), doc::data__parse_highd);
  m.def(
      "load_highd",
      [](py::handle tracks_path, const HighdOptions& options) {
        return unwrap(load_highd(path_of(tracks_path), options));
      },
      py::arg("tracks_path"), py::arg("options") = HighdOptions(), doc::data__load_highd);

  Struct<CitySimOptions>(m, "CitySimOptions", doc::data__CitySimOptions)
      .ASVP_RW(CitySimOptions, fps)
      .ASVP_RW(CitySimOptions, flip_y)
      .ASVP_RW(CitySimOptions, lane_width)
      .ASVP_RW(CitySimOptions, accel_window)
      .ASVP_RW(CitySimOptions, margin)
      .done(true);
  m.def(
      "parse_citysim",
      [](const std::string& text, const std::string& origin, const CitySimOptions& options) {
        return unwrap(parse_citysim(text, origin, options));
      },
      py::arg("text"), py::arg("origin") = "citysim", py::arg("options") = CitySimOptions(),
      doc::data__parse_citysim);
  m.def(
      "load_citysim",
      [](py::handle path, const CitySimOptions& options) { return unwrap(load_citysim(path_of(path), options)); },
      py::arg("path"), py::arg("options") = CitySimOptions(), doc::data__load_citysim);
}

void bind_i80_pairs(py::module_& m) {
  Struct<CarFollowingSample>(m, "CarFollowingSample", doc::data__CarFollowingSample)
      .ASVP_RO(CarFollowingSample, time)
      .ASVP_RO(CarFollowingSample, frame)
      .ASVP_RO(CarFollowingSample, follower_x)
      .ASVP_RO(CarFollowingSample, follower_y)
      .ASVP_RO(CarFollowingSample, follower_speed)
      .ASVP_RO(CarFollowingSample, follower_accel)
      .ASVP_RO(CarFollowingSample, lane)
      .ASVP_RO(CarFollowingSample, space_headway)
      .ASVP_RO(CarFollowingSample, time_headway)
      .ASVP_RO(CarFollowingSample, leader_y)
      .ASVP_RO(CarFollowingSample, leader_speed)
      .ASVP_RO(CarFollowingSample, leader_accel)
      .done(false);
  Struct<CarFollowingPair>(m, "CarFollowingPair", doc::data__CarFollowingPair)
      .ASVP_RO(CarFollowingPair, pair_id)
      .ASVP_RO(CarFollowingPair, base_id)
      .ASVP_RO(CarFollowingPair, segment)
      .ASVP_RO(CarFollowingPair, follower_id)
      .ASVP_RO(CarFollowingPair, leader_id)
      .ASVP_RO(CarFollowingPair, duration)
      .ASVP_RO(CarFollowingPair, follower_length)
      .ASVP_RO(CarFollowingPair, follower_width)
      .ASVP_RO(CarFollowingPair, leader_length)
      .ASVP_RO(CarFollowingPair, leader_width)
      .ASVP_RO(CarFollowingPair, follower_class)
      .ASVP_RO(CarFollowingPair, leader_class)
      .ASVP_RO(CarFollowingPair, samples)
      .def("as_arrays", &pair_arrays,
           "The samples as a dict of numpy arrays (one entry per sample, named like the CarFollowingSample "
           "fields; frame and lane int, the rest float64), in the units of the fields.")
      .done(false, false)
      .def("__repr__", [](const CarFollowingPair& p) {
        return "CarFollowingPair(pair_id=" + std::string(py::repr(py::str(p.pair_id))) +
               ", follower_id=" + std::to_string(p.follower_id) + ", leader_id=" + std::to_string(p.leader_id) +
               ", samples=" + std::to_string(p.samples.size()) + ")";
      });
  m.def(
      "parse_i80_pairs",
      [](const std::string& csv, const std::string& origin) { return unwrap(parse_i80_pairs(csv, origin)); },
      py::arg("csv"), py::arg("origin") = "csv", doc::data__parse_i80_pairs);
  m.def(
      "load_i80_pairs", [](py::handle path) { return unwrap(load_i80_pairs(path_of(path))); }, py::arg("path"),
      doc::data__load_i80_pairs);
  m.def(
      "pair_scene",
      [](const CarFollowingPair& pair, double lane_width) {
        if (!std::isfinite(lane_width) || !(lane_width > 0.0))
          throw py::value_error("pair_scene: lane_width must be a positive number");
        return pair_scene(pair, lane_width);
      },
      py::arg("pair"), py::arg("lane_width") = 3.7, doc::data__pair_scene);
}

void bind_methods(py::module_& m) {
  Struct<Method>(m, "Method", doc::data__Method)
      .ASVP_RO(Method, name)
      .ASVP_RO(Method, description)
      .ASVP_RO(Method, source)
      .ASVP_RO(Method, overrides)
      .ASVP_RO(Method, params)
      .done(false, false)
      .def("__repr__", [](const Method& x) {
        return "Method(name=" + std::string(py::repr(py::str(x.name))) + ", source=" +
               std::string(py::repr(py::str(x.source))) + ", overrides=" + std::string(py::repr(py::str(x.overrides))) +
               ")";
      });
  m.def("builtin_methods", [] { return copy_tuple(builtin_methods()); }, doc::data__builtin_methods);
  m.def(
      "parse_method",
      [](const std::string& json_text, const std::string& source) { return unwrap(parse_method(json_text, source)); },
      py::arg("json_text"), py::arg("source") = "text", doc::data__parse_method);
  m.def(
      "find_method", [](const std::string& name_or_path) { return unwrap(find_method(name_or_path)); },
      py::arg("name_or_path"), doc::data__find_method);
  m.def(
      "find_methods", [](const std::string& list) { return unwrap(find_methods(list)); }, py::arg("list"),
      doc::data__find_methods);
  m.def("differences_from_default", &differences_from_default, py::arg("params"),
        doc::data__differences_from_default);
}

#undef ASVP_RW
#undef ASVP_RO

}  // namespace

void bind_data(py::module_& parent) {
  py::module_ m = parent.def_submodule("data", "Readers and writers around the planner (asvp_data).");
  // A new reference kept for the life of the process (never released at exit).
  g_data_error = PyErr_NewExceptionWithDoc(
      "asvp.data.DataError",
      "A snapshot, CommonRoad file, parameter or example could not be read: the message names the field, "
      "line, element or file (the C++ asvp::data::Error message). A subclass of ValueError.",
      PyExc_ValueError, nullptr);
  if (g_data_error == nullptr) throw py::error_already_set();
  m.attr("DataError") = py::handle(g_data_error);
  bind_snapshot(m);
  bind_params_io(m);
  bind_commonroad(m);
  bind_recorded_readers(m);
  bind_i80_pairs(m);
  bind_methods(m);
}

}  // namespace asvp_py

#else

namespace asvp_py {
void bind_data(py::module_&) {}
}  // namespace asvp_py

#endif
