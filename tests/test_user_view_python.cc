// The user's problem of tests/user_problem.h (its own SIMD kernel) from Python: this executable
// registers it, embeds the interpreter and imports the cipg package of the build tree over the
// extension module's code compiled into this executable (python/src, the same registry), so
// cipg.VectorEnv steps the user's kernel through the batch engine and cipg.make steps the scalar
// model; the two are compared bit for bit with Gymnasium's next-step autoreset done by hand.
#include <gtest/gtest.h>
#include <pybind11/embed.h>

#include <string>

#include "tests/user_problem.h"

extern "C" PyObject* PyInit__core();  // python/src/module.cc (PYBIND11_MODULE(_core, ...))

namespace {

namespace py = pybind11;

constexpr const char* kScript = R"(
import sys
sys.path.insert(0, package_dir)
import _cipg_user_view_core
sys.modules["cipg._core"] = _cipg_user_view_core   # the package's extension module is this process's
import numpy as np
import cipg

N = 24
venv = cipg.VectorEnv("user_drift", N, max_episode_steps=25)
assert venv._raw.kind == "simd", venv._raw.kind
envs = [cipg.make("user_drift", max_episode_steps=25) for _ in range(N)]
obs, _ = venv.reset(seed=70)
expected = np.array([e.reset(seed=70 + i)[0] for i, e in enumerate(envs)])
assert np.array_equal(obs, expected)
actions = np.random.default_rng(4).integers(3, size=(100, N))
pending = np.zeros(N, dtype=bool)
ended = 0
for t in range(100):
    obs, rew, term, trunc, _ = venv.step(actions[t])
    for i, e in enumerate(envs):
        if pending[i]:
            o, r, te, tr = e.reset()[0], 0.0, False, False
            pending[i] = False
        else:
            o, r, te, tr, _ = e.step(int(actions[t, i]))
            pending[i] = te or tr
            ended += te or tr
        assert np.array_equal(obs[i], o), (t, i, obs[i], o)
        assert rew[i] == r and term[i] == te and trunc[i] == tr, (t, i)
assert ended > N, ended
result = ended
)";

TEST(UserView, PythonStepsTheUsersSimdKernelThroughTheBatchEngine) {
  user_problem::register_drift();
  if (!Py_IsInitialized()) PyImport_AppendInittab("_cipg_user_view_core", &PyInit__core);
  py::scoped_interpreter interpreter;
  py::dict scope;
  scope["__builtins__"] = py::module_::import("builtins");
  scope["package_dir"] = CIPG_PYTHON_PACKAGE_DIR;
  try {
    py::exec(kScript, scope);
  } catch (const py::error_already_set& e) {
    FAIL() << e.what();
  }
  EXPECT_GT(scope["result"].cast<int>(), 24);
}

}  // namespace
