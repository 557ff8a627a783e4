// SPDX-License-Identifier: MIT
// What both the live kiosk and headless replay run on: the loaded bundle, its engine, and the
// screen flow, created once at start-up (all allocation happens here).
#pragma once

#include <memory>
#include <string>

#include "core/bundle/bundle.h"
#include "core/retrieval/retrieval.h"
#include "firmware_app/app/engine_retriever.h"
#include "firmware_app/app/options.h"
#include "firmware_app/flow/flow.h"

namespace sketchmo::kiosk {

struct KioskCore {
  Bundle bundle;
  Engine engine;
  PartialMatcher partial;  // provisional candidates while drawing
  std::unique_ptr<EngineRetriever> retriever;
  std::unique_ptr<Flow> flow;
  // Loads options.bundle and starts the flow at options.width x options.height. False with
  // *error ("PATH: what") when the bundle cannot be used.
  bool Load(const KioskOptions& options, std::string* error);
};

}  // namespace sketchmo::kiosk
