#pragma once
/// \file
/// \brief The person model's flags, shared by `sensei active` and `sensei demo`:
/// --person-delay, --person-tremor, --person-precision, --person-give-up and --person-seed
/// (live/person_model.hpp). Values out of range exit 2 with one line, before any work.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "sensei/app/method/person_settings.hpp"

namespace sensei::app::cli {

/// \brief The flags' text where it is not a settings field already.
struct PersonFlags {
  std::string precision;  ///< "M,RAD" as given; empty when the flag is absent
  std::uint64_t seed = 0;
  CLI::Option* seed_option = nullptr;
};

/// Adds the person flags to `command`, writing delay, tremor and give-up into `settings` at
/// once; call apply_person_flags in the command's callback for the rest.
void add_person_flags(CLI::App* command, method::PersonModelSettings& settings, PersonFlags& flags);

/// Copies --person-precision into `settings` and --person-seed, when given, into `seed`.
void apply_person_flags(const PersonFlags& flags, method::PersonModelSettings& settings,
                        std::optional<std::uint64_t>& seed);

}  // namespace sensei::app::cli
