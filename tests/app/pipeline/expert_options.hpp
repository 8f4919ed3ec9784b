#pragma once
// The expert factories' tests (pipeline and cli): options naming an expert, and the one-line
// OptionError a factory's check gives for them.
#include <string>

#include "sensei/app/option_error.hpp"
#include "sensei/app/pipeline/active_run.hpp"

namespace sensei::app::testing {

/// Default active-run options with `expert` as the expert.
inline pipeline::ActiveOptions options_of(const std::string& expert) {
  pipeline::ActiveOptions o;
  o.expert = expert;
  return o;
}

/// The OptionError's message `factory.check(o)` throws; empty when it accepts `o`.
inline std::string option_error_of(const pipeline::ExpertFactory& factory,
                                   const pipeline::ActiveOptions& o) {
  try {
    factory.check(o);
  } catch (const OptionError& e) {
    return e.what();
  }
  return "";
}

}  // namespace sensei::app::testing
