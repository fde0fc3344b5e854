// shaker._shaker: the compiled part of the Python package. A Simulation is a run of
// shaker-box made from its flags, advanced with the GIL released; the package around it
// (python/shaker) gives it its Python shape.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>

#include "command_line.hpp"
#include "eos/command.hpp"
#include "normal_form/command.hpp"
#include "live_run.hpp"
#include "stop_handlers.hpp"

namespace py = pybind11;
using shaker::python::LiveRun;

namespace {

py::dict summary_dict(const shaker::Summary& s) {
  py::dict d;
  for (const auto& e : s.entries) {
    if (e.is_text)
      d[py::str(e.name)] = py::str(e.text);
    else
      d[py::str(e.name)] = py::float_(e.number);
  }
  return d;
}

py::array_t<double> array_of(std::vector<double>&& v) {
  auto* owned = new std::vector<double>(std::move(v));
  py::capsule free_it(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>({owned->size()}, {sizeof(double)}, owned->data(), free_it);
}

// A run another thread is advancing (its GIL released) is neither read nor advanced.
LiveRun& idle(LiveRun& run) {
  if (run.busy)
    throw std::runtime_error("the simulation is advancing in another thread: wait for its advance_to to return");
  return run;
}

// Marks a run busy for one advance_to, from before the GIL is released to after it is
// taken back.
struct Advancing {
  explicit Advancing(LiveRun& r) : run(idle(r)) { run.busy = true; }
  ~Advancing() { run.busy = false; }
  Advancing(const Advancing&) = delete;
  LiveRun& run;
};

}  // namespace

PYBIND11_MODULE(_shaker, m) {
  m.doc() = "The compiled core of shaker: a run of shaker-box held in memory";
  // Refusals are the command's one-line messages, as ValueError; a run's failure is
  // RuntimeError; a signal during a run is KeyboardInterrupt, the run kept to continue.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const shaker::python::RunInterrupted& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  // A command run in this process: its refusal a ValueError, its stop a KeyboardInterrupt
  // (its checkpoint kept), with the GIL released and the scenes' stop handlers meanwhile.
  const auto command = [&m](const char* name, const char* program, auto run) {
    m.def(
        name,
        [program, run](const std::vector<std::string>& flags) {
          shaker::python::CommandLine line(program, flags);
          std::string refusal;
          int status = 0;
          {
            py::gil_scoped_release release;
            shaker::python::StopHandlers handlers;
            status = run(line.argc(), line.argv.data(), [&](const std::string& what) { refusal = what; });
          }
          if (status == 130)
            throw shaker::python::RunInterrupted(std::string(program) +
                                                 " was stopped with its checkpoint; continue it with resume=True");
          if (status != 0) throw std::invalid_argument(refusal.empty() ? std::string(program) + " failed" : refusal);
        },
        py::arg("flags"), "Runs the command with these flags in this process; ValueError with its message if it refuses");
  };
  command("eos_command", "shaker-eos", [](int argc, char** argv, const auto& say) {
    return shaker::eos::eos_command(argc, argv, say);
  });
  command("normal_form_command", "shaker-normal-form", [](int argc, char** argv, const auto& say) {
    return shaker::continuum::normal_form_command(argc, argv, say);
  });

  py::class_<LiveRun>(m, "BoxRun", "A run of a box scene, advanced on demand")
      .def_static(
          "start",
          [](const std::string& scene, const std::vector<std::string>& flags, const std::vector<std::string>& observers) {
            std::unique_ptr<LiveRun> run;
            {
              py::gil_scoped_release release;
              run = shaker::python::start_run(scene, flags, observers);
            }
            if (!run) throw std::invalid_argument("--help: the flags were printed; no run was made");
            return run;
          },
          py::arg("scene"), py::arg("flags"), py::arg("observers") = std::vector<std::string>{},
          "Starts (or with --resume continues) the run of the scene (box, bubble, coarsening, dense-nucleation, "
          "tilted) that its command's flags describe, with the fewest compiled observers that hold `observers`")
      .def(
          "advance_to",
          [](LiveRun& run, double t, py::object progress) {
            // progress(time) after the samples on the way, at most every 0.1 s of wall time,
            // with the GIL; an exception it raises stops the run (with its checkpoint) and
            // is raised from here.
            std::optional<py::error_already_set> failure;
            std::function<void(double)> after_sample;
            if (!progress.is_none()) {
              auto last = std::chrono::steady_clock::now() - std::chrono::seconds(1);
              after_sample = [&](double now) {
                const auto clock = std::chrono::steady_clock::now();
                if (failure || clock - last < std::chrono::milliseconds(100)) return;
                last = clock;
                py::gil_scoped_acquire gil;
                try {
                  progress(now);
                } catch (py::error_already_set& e) {
                  failure.emplace(std::move(e));
                  shaker::stop_signals.fetch_add(1);
                }
              };
            }
            const Advancing advancing(run);
            try {
              py::gil_scoped_release release;
              run.advance_to(t, after_sample);
            } catch (const shaker::python::RunInterrupted&) {
              if (failure) throw std::move(*failure);
              throw;
            }
            if (failure) throw std::move(*failure);
          },
          py::arg("t"), py::arg("progress") = py::none(),
          "Runs on to time t, sampling as the command does; at --t-end the run completes")
      .def_property_readonly("time", [](LiveRun& r) { return idle(r).time(); })
      .def_property_readonly("t_end", [](LiveRun& r) { return idle(r).options().t_end; })
      .def_property_readonly("steps", [](LiveRun& r) { return idle(r).steps(); })
      .def_property_readonly("events", [](LiveRun& r) { return idle(r).events(); })
      .def_property_readonly("collisions", [](LiveRun& r) { return idle(r).collisions(); })
      .def_property_readonly("wall_hits", [](LiveRun& r) { return idle(r).wall_hits(); })
      .def_property_readonly("size", [](LiveRun& r) { return idle(r).size(); })
      .def_property_readonly("engine", [](LiveRun& r) { return idle(r).options().engine; })
      .def_property_readonly("completed", [](LiveRun& r) { return idle(r).completed(); })
      .def_property_readonly("output", [](LiveRun& r) { return idle(r).output(); })
      .def_property_readonly("config", [](LiveRun& r) { return idle(r).config(); })
      .def_property_readonly("warnings", [](LiveRun& r) { return idle(r).warnings(); })
      .def("observers",
           [](LiveRun& r) {
             std::vector<std::pair<std::string, std::vector<std::string>>> named;
             for (auto& [name, outputs] : idle(r).observers()) named.emplace_back(name, outputs);
             return named;
           },
           "The run's observers: (name, the paths it writes) in the scene's order")
      .def("summary", [](LiveRun& r) { return summary_dict(idle(r).summary()); })
      .def("series_names", [](LiveRun& r) { return idle(r).series_names(); })
      .def("datasets", [](LiveRun& r) { return idle(r).datasets(); }, "(path, dimensions) of every dataset so far")
      .def("dataset", [](LiveRun& r, const std::string& path) { return array_of(idle(r).dataset(path)); })
      .def("rows",
           [](LiveRun& r, const std::string& path) {
             shaker::h5::Rows rows = idle(r).rows(path);
             return array_of(std::move(rows.values)).reshape({rows.rows, rows.width});
           })
      .def("state", [](LiveRun& r) {
        std::vector<double> x, y, vx, vy;
        idle(r).state(x, y, vx, vy);
        return py::make_tuple(array_of(std::move(x)), array_of(std::move(y)), array_of(std::move(vx)),
                              array_of(std::move(vy)));
      });
}
