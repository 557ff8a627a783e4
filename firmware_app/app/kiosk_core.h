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
#include "firmware_app/messages/messages.h"
#include "firmware_app/render/screens.h"

namespace sketchmo::kiosk {

struct KioskCore {
  Bundle bundle;
  Engine engine;
  // Provisional candidates while drawing: the engine's own matcher (Engine::scan()) where it
  // keeps one, else this one, so a bundle's points are never projected into two.
  PartialMatcher partial;
  std::unique_ptr<EngineRetriever> retriever;
  std::unique_ptr<Flow> flow;
  // Why the kiosk is out of order ("PATH: what"), or "" when it is in service.
  std::string out_of_order;
  // The languages offered (options.languages, the start language among them) and how the
  // screens read; what was wrong with the catalogues ("PATH:LINE: what"), for the journal.
  std::vector<Catalogue> languages;
  std::vector<std::string> language_problems;
  ScreenLook look;
  // The code of the flow's current language ("en" before anything is loaded).
  std::string LanguageCode() const;

  // Loads options.bundle and starts the flow at options.width x options.height. Fails with
  // "PATH: what" when the bundle cannot be used.
  Status Load(const KioskOptions& options);
  // Load(), and when the bundle cannot be used, the flow in its out-of-order state instead,
  // with the error as its staff line (and in out_of_order). Fails only when not even that can
  // start (a bad canvas size). Use a fresh KioskCore for each call.
  Status LoadOrShowOutOfOrder(const KioskOptions& options);
};

}  // namespace sketchmo::kiosk
