#pragma once
// An objective handed to NLopt that keeps its exceptions. NLopt turns an exception thrown by the objective into a
// bare "nlopt failure"; this adapter stores ours (a full disk, a failed run) and stops the optimiser, and
// optimize() rethrows it with its message. An nlopt::forced_stop thrown by the objective itself (a budget it
// keeps) passes through as NLopt's own stop. Header-only: the search library (optimizer.cpp) and the
// calibration library both use it, and the search library exports nothing but its interface.
#include <nlopt.hpp>

#include <exception>
#include <functional>
#include <utility>
#include <vector>

namespace aerobpm {

class NloptCall {
 public:
  using Function = std::function<double(const std::vector<double>&)>;

  NloptCall(nlopt::opt& opt, Function f) : f_(std::move(f)) { opt.set_min_objective(&NloptCall::call, this); }
  NloptCall(const NloptCall&) = delete;
  NloptCall& operator=(const NloptCall&) = delete;

  // opt.optimize(x, f), with the objective's own exception, if it threw one, in place of NLopt's forced stop.
  // Some methods (CRS2 while it draws its first population) do not look at the stop and return as usual: the
  // exception is rethrown then too.
  nlopt::result optimize(nlopt::opt& opt, std::vector<double>& x, double& f) {
    nlopt::result r{};
    try {
      r = opt.optimize(x, f);
    } catch (const nlopt::forced_stop&) {
      if (error_) std::rethrow_exception(error_);
      throw;
    }
    if (error_) std::rethrow_exception(error_);
    return r;
  }

 private:
  static double call(const std::vector<double>& x, std::vector<double>&, void* data) {
    NloptCall& self = *static_cast<NloptCall*>(data);
    if (self.error_) throw nlopt::forced_stop();  // a method that goes on after the stop runs nothing more
    try {
      return self.f_(x);
    } catch (const nlopt::forced_stop&) {
      throw;
    } catch (...) {
      self.error_ = std::current_exception();
      throw nlopt::forced_stop();
    }
  }

  Function f_;
  std::exception_ptr error_;
};

}  // namespace aerobpm
