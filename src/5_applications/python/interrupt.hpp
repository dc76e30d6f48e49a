#pragma once
// Long calls (compiling, learning, evaluating) release the GIL, so that other Python threads run,
// and stop on Ctrl-C. Python runs its signal handlers only on the main thread and only when asked
// (PyErr_CheckSignals, with the GIL), so the thread that called into the module asks every 50 ms
// and turns the answer into the library's stop callback; the library then ends at its next poll
// and throws rmdp::Stopped, which is raised as rmdp.Interrupted, a KeyboardInterrupt.

#include <pybind11/pybind11.h>

#include <functional>

namespace rmdp::python {

/// The library's stop callback, as `work` receives it.
using StopCallback = std::function<bool()>;

/// Creates rmdp.Interrupted (a KeyboardInterrupt) in `m`.
void bind_interrupt(pybind11::module_& m);

/// Runs `work(stop)` on a worker thread with the GIL released, while the calling thread waits and
/// asks Python every 50 ms whether a signal arrived. Once a signal handler has raised (Ctrl-C:
/// KeyboardInterrupt), `stop` returns true; when `work` ends, rmdp.Interrupted is raised with the
/// library's message (chained to the KeyboardInterrupt), or the handler's own exception. An
/// exception of `work` itself is rethrown, to be translated (errors.hpp). `work` may call `stop`
/// from any thread; it must not touch Python objects.
void run_interruptibly(const std::function<void(const StopCallback& stop)>& work);

/// The same on the calling thread, for work bound to it (an in-process compilation: the Prolog
/// engine belongs to the thread that started it). `stop` may be called only on this thread: it
/// takes the GIL to ask Python, at most every 50 ms.
void run_interruptibly_here(const std::function<void(const StopCallback& stop)>& work);

}  // namespace rmdp::python
