#include "interrupt.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <string>
#include <thread>

#include "rmdp/0_base/base/error.hpp"

namespace py = pybind11;

namespace rmdp::python {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::chrono::milliseconds poll_interval{50};

PyObject* interrupted_class = nullptr;

// What the calling thread learned from Python's signal handlers while the work ran: the exception a
// handler raised, fetched so that the GIL can be released again with no error pending.
class SignalWatch {
 public:
  ~SignalWatch() {
    if (type_ == nullptr) return;
    py::gil_scoped_acquire acquire;
    Py_XDECREF(type_);
    Py_XDECREF(value_);
    Py_XDECREF(traceback_);
  }

  /// Called without the GIL: takes it, runs the pending handlers, keeps what one raised.
  void poll() {
    if (seen()) return;
    py::gil_scoped_acquire acquire;
    if (PyErr_CheckSignals() == 0) return;
    PyErr_Fetch(&type_, &value_, &traceback_);
    PyErr_NormalizeException(&type_, &value_, &traceback_);
    seen_.store(true);
  }
  bool seen() const { return seen_.load(); }

  /// With the GIL, after the work has ended with `failure` (or none): raises what the user must
  /// see.
  void finish(std::exception_ptr failure) {
    if (seen()) raise_signal(failure);
    if (failure) std::rethrow_exception(failure);
  }

 private:
  [[noreturn]] void raise_signal(std::exception_ptr failure) {
    PyObject *type = type_, *value = value_, *traceback = traceback_;
    type_ = value_ = traceback_ = nullptr;
    if (!PyErr_GivenExceptionMatches(type, PyExc_KeyboardInterrupt)) {
      PyErr_Restore(type, value, traceback);
      throw py::error_already_set();
    }
    std::string message = "interrupted";
    if (failure) {
      try {
        std::rethrow_exception(failure);
      } catch (const Stopped& stopped) {
        message = std::string("interrupted: ") + stopped.what();
      } catch (...) {
      }
    }
    PyObject* instance = PyObject_CallFunction(interrupted_class, "s", message.c_str());
    if (instance == nullptr) {
      Py_XDECREF(type);
      Py_XDECREF(value);
      Py_XDECREF(traceback);
      throw py::error_already_set();
    }
    if (traceback != nullptr) PyException_SetTraceback(value, traceback);
    Py_XDECREF(traceback);
    Py_INCREF(value);
    PyException_SetCause(instance, value);    // steals the new reference
    PyException_SetContext(instance, value);  // steals the caller's
    Py_XDECREF(type);
    PyErr_SetObject(interrupted_class, instance);
    Py_DECREF(instance);
    throw py::error_already_set();
  }

  std::atomic<bool> seen_{false};
  PyObject* type_ = nullptr;
  PyObject* value_ = nullptr;
  PyObject* traceback_ = nullptr;
};

}  // namespace

void bind_interrupt(py::module_& m) {
  interrupted_class = PyErr_NewExceptionWithDoc(
      "rmdp.Interrupted",
      "A long call stopped by Ctrl-C (a KeyboardInterrupt): the message says where the work "
      "stopped; __cause__ is the KeyboardInterrupt.",
      PyExc_KeyboardInterrupt, nullptr);
  if (interrupted_class == nullptr) throw py::error_already_set();
  m.add_object("Interrupted", py::handle(interrupted_class));
}

void run_interruptibly(const std::function<void(const StopCallback& stop)>& work) {
  SignalWatch watch;
  std::exception_ptr failure;
  {
    py::gil_scoped_release release;
    std::mutex mutex;
    std::condition_variable ended;
    bool done = false;
    const StopCallback stop = [&watch] { return watch.seen(); };
    std::thread worker([&] {
      try {
        work(stop);
      } catch (...) {
        failure = std::current_exception();
      }
      const std::lock_guard<std::mutex> lock(mutex);
      done = true;
      ended.notify_one();
    });
    for (;;) {
      std::unique_lock<std::mutex> lock(mutex);
      if (ended.wait_for(lock, poll_interval, [&] { return done; })) break;
      lock.unlock();
      watch.poll();
    }
    worker.join();
  }
  watch.finish(failure);
}

void run_interruptibly_here(const std::function<void(const StopCallback& stop)>& work) {
  SignalWatch watch;
  std::exception_ptr failure;
  {
    py::gil_scoped_release release;
    Clock::time_point next_poll = Clock::now() + poll_interval;
    const StopCallback stop = [&] {
      if (!watch.seen() && Clock::now() >= next_poll) {
        watch.poll();
        next_poll = Clock::now() + poll_interval;
      }
      return watch.seen();
    };
    try {
      work(stop);
    } catch (...) {
      failure = std::current_exception();
    }
  }
  watch.finish(failure);
}

}  // namespace rmdp::python
