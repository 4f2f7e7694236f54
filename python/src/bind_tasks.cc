// cipg._core.task_registration: what the task table says about offering a task through
// Gymnasium's registry (tasks/task.h, GymnasiumRegistration), read by python/cipg/registration.py.
#include <cmath>
#include <string>

#include "python/src/bindings.h"
#include "tasks/task.h"

namespace cipg::python {

void bind_tasks(py::module_& m) {
  m.def(
      "task_registration",
      [](const std::string& id) -> py::object {
        for (const Task& t : task_registry()) {
          if (t.id != id) continue;
          const GymnasiumRegistration& g = t.gymnasium;
          py::dict d;
          d["name"] = g.name;
          d["exact"] = g.exact;
          d["reward_threshold"] = std::isnan(g.reward_threshold) ? py::object(py::none()) : py::float_(g.reward_threshold);
          d["render_fps"] = g.render_fps;
          d["paper"] = t.paper;
          d["title"] = t.title;
          return d;
        }
        return py::none();
      },
      py::arg("id"),
      "The task table's Gymnasium registration of environment `id` (name, exact, reward_threshold, render_fps, "
      "paper, title), or None when no task is registered for it.");
}

}  // namespace cipg::python
