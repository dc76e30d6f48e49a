// Scoped handles of the SWI-Prolog C API: frames, open queries, string buffers, records.
#pragma once

#include <SWI-Prolog.h>

#include <stdexcept>

namespace rmdp::kb::detail {

// A foreign frame: every term_t created while it is open is released, and
// every binding made is undone, when it is discarded.  Without a frame,
// term refs created by C code called from outside Prolog live forever.
//
// The frame also marks the string-buffer stack and releases it on exit.
// Text conversions such as PL_atom_mbchars and PL_get_nchars with REP_UTF8
// push a conversion buffer there even with BUF_DISCARDABLE; inside a
// foreign predicate Prolog pops them when the predicate returns, but C code
// calling into Prolog from outside must do it itself.  Without the mark,
// every converted compound term left a buffer behind until libswipl
// aborted with "Too many stacked strings".
class ForeignFrame {
 public:
  ForeignFrame() : fid_(PL_open_foreign_frame()) {
    if (fid_ == 0)
      throw std::runtime_error("rmdp::kb: PL_open_foreign_frame failed (out of local stack)");
    PL_mark_string_buffers(&strings_);
  }
  ~ForeignFrame() {
    PL_release_string_buffers_from_mark(strings_);
    PL_discard_foreign_frame(fid_);
  }
  ForeignFrame(const ForeignFrame&) = delete;
  ForeignFrame& operator=(const ForeignFrame&) = delete;
  // Undo bindings and release term refs made since the frame was opened.
  void rewind() { PL_rewind_foreign_frame(fid_); }

 private:
  fid_t fid_;
  buf_mark_t strings_ = 0;
};

// An open query.  PL_cut_query keeps the bindings (needed to read results);
// the enclosing ForeignFrame then discards them.  Must be destroyed before
// the frame it was opened in.
//
// PL_Q_NORMAL, not PL_Q_NODEBUG: with PL_Q_NODEBUG the VM does not call
// user:prolog_exception_hook/4, which we need to locate runtime errors in
// the knowledge base (observed with 9.0.4).  The debugger cannot start
// anyway: PL_Q_CATCH_EXCEPTION, debug_on_error=false, and the runtime
// catches every exception itself.
class OpenQuery {
 public:
  OpenQuery(predicate_t pred, term_t args)
      : qid_(PL_open_query(nullptr, PL_Q_NORMAL | PL_Q_CATCH_EXCEPTION, pred, args)) {
    if (qid_ == 0) throw std::runtime_error("rmdp::kb: PL_open_query failed (out of stack)");
  }
  ~OpenQuery() { close(); }
  OpenQuery(const OpenQuery&) = delete;
  OpenQuery& operator=(const OpenQuery&) = delete;

  bool next() { return PL_next_solution(qid_) != 0; }
  [[nodiscard]] term_t exception() const { return PL_exception(qid_); }
  void close() {
    if (qid_ != 0) {
      PL_cut_query(qid_);
      qid_ = 0;
    }
  }

 private:
  qid_t qid_;
};

// Releases the string buffers pushed by one text conversion (see
// ForeignFrame): a single query may convert any number of terms.
class StringsMark {
 public:
  StringsMark() { PL_mark_string_buffers(&mark_); }
  ~StringsMark() { PL_release_string_buffers_from_mark(mark_); }
  StringsMark(const StringsMark&) = delete;
  StringsMark& operator=(const StringsMark&) = delete;

 private:
  buf_mark_t mark_ = 0;
};

// A record (a copy of a term outside the stacks), e.g. a prepared goal.
struct RecordDeleter {
  void operator()(record_t r) const noexcept {
    if (r != nullptr) PL_erase(r);
  }
};

}  // namespace rmdp::kb::detail
