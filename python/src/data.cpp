/// @file data.cpp
/// asvp.data: JSON snapshots, result JSON, parameters by name, CommonRoad, built-in examples.
/// Every C++ Expected error becomes asvp.data.DataError (a ValueError) with the C++ message.

#include "common.hpp"

#ifdef ASVP_PY_WITH_DATA

#include <string>
#include <utility>

#include "asvp/data/commonroad.hpp"
#include "asvp/data/examples.hpp"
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
}

}  // namespace asvp_py

#else

namespace asvp_py {
void bind_data(py::module_&) {}
}  // namespace asvp_py

#endif
