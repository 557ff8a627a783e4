// SPDX-License-Identifier: MIT
#include "firmware_app/app/kiosk_core.h"

#include <cmath>

namespace sketchmo::kiosk {

bool KioskCore::Load(const KioskOptions& options, std::string* error) {
  if (options.bundle.empty()) {
    *error = "no bundle given (--bundle FILE)";
    return false;
  }
  const Status load = LoadBundle(options.bundle, &bundle);
  if (!load.ok()) {
    *error = load.error;
    return false;
  }
  std::string why;
  if (!engine.Init(&bundle, &why)) {
    *error = options.bundle + ": " + why;
    return false;
  }
  if (!partial.Init(&bundle, &why)) {
    *error = options.bundle + ": " + why;
    return false;
  }
  retriever = std::make_unique<EngineRetriever>(&engine, &partial);
  flow = std::make_unique<Flow>();
  FlowConfig config;
  config.width = options.width;
  config.height = options.height;
  config.idle_timeout_us = static_cast<std::int64_t>(std::llround(options.idle_timeout_s * 1e6));
  return flow->Init(config, &bundle, retriever.get(), error);
}

}  // namespace sketchmo::kiosk
