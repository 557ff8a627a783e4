// SPDX-License-Identifier: MIT
#include "firmware_app/app/kiosk_core.h"

#include <cmath>

namespace sketchmo::kiosk {

bool KioskCore::Load(const KioskOptions& options, std::string* error) {
  if (options.bundle.empty()) {
    *error = "no bundle given (--bundle FILE)";
    return false;
  }
  BundleLoadOptions load_options;
  load_options.verify_content_hash = !options.no_hash_check;
  const Status load = LoadBundle(options.bundle, &bundle, load_options);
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
  config.trail = options.trail;
  return flow->Init(config, &bundle, retriever.get(), error);
}

bool KioskCore::LoadOrShowOutOfOrder(const KioskOptions& options, std::string* error) {
  std::string why;
  if (Load(options, &why)) return true;
  out_of_order = why;
  // Nothing of a half-loaded bundle is kept: the flow of this state reads none of it.
  retriever.reset();
  bundle = Bundle{};
  flow = std::make_unique<Flow>();
  FlowConfig config;
  config.width = options.width;
  config.height = options.height;
  return flow->InitOutOfOrder(config, why, error);
}

}  // namespace sketchmo::kiosk
