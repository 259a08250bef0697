#pragma once
// The localization component's parameters (components/localization/config/localization.yaml
// lists them with their defaults and the thesis values).

#include <humanav/localization/localizer.hpp>
#include <humanav/runtime/params.hpp>

namespace humanav::localization {

/// LocalizerOptions from the parameters (defaults: LocalizerOptions{}); ParamError naming the
/// key for a bad value.
LocalizerOptions read_options(runtime::Params& params);

}  // namespace humanav::localization
