// SPDX-License-Identifier: MIT
#include "firmware_app/app/kiosk_core.h"

#include <algorithm>
#include <cmath>

namespace sketchmo::kiosk {
namespace {

// The catalogues of the languages offered, the start language first when it is not among
// them; the flow's language settings and the screens' look from them.
void LoadLanguages(const KioskOptions& o, KioskCore* core, FlowConfig* config) {
  std::vector<std::string> codes = o.languages;
  if (std::find(codes.begin(), codes.end(), o.language) == codes.end())
    codes.insert(codes.begin(), o.language);
  core->language_problems.clear();
  core->languages = LoadCatalogues(o.messages_dir, codes, &core->language_problems);
  config->languages = static_cast<int>(core->languages.size());
  config->start_language = 0;
  bool found = false;
  for (std::size_t i = 0; i < core->languages.size(); ++i) {
    if (core->languages[i].code() == o.language) {
      config->start_language = static_cast<int>(i);
      found = true;
    }
  }
  if (!found)
    core->language_problems.push_back("language " + o.language + ": not available; starting in " +
                                      core->languages.front().code());
  config->left_handed = o.left_handed;
  core->look.languages = core->languages;
  core->look.large_text = o.large_text;
  core->look.high_contrast = o.high_contrast;
}

}  // namespace

std::string KioskCore::LanguageCode() const {
  const auto k = flow ? static_cast<std::size_t>(flow->language()) : languages.size();
  return k < languages.size() ? languages[k].code() : "en";
}

Status KioskCore::Load(const KioskOptions& options) {
  if (options.bundle.empty()) return Status::Fail("no bundle given (--bundle FILE)");
  BundleLoadOptions load_options;
  load_options.verify_content_hash = !options.no_hash_check;
  if (Status init = LoadForSearch(options.bundle, load_options, &bundle, &engine); !init.ok())
    return init;
  const PartialMatcher* provisional = engine.scan();
  if (!provisional) {
    if (const Status init = partial.Init(&bundle); !init.ok()) {
      return Status::Fail(options.bundle + ": " + init.error);
    }
    provisional = &partial;
  }
  retriever = std::make_unique<EngineRetriever>(&engine, provisional);
  flow = std::make_unique<Flow>();
  FlowConfig config;
  config.width = options.width;
  config.height = options.height;
  config.idle_timeout_us = static_cast<std::int64_t>(std::llround(options.idle_timeout_s * 1e6));
  LoadLanguages(options, this, &config);
  config.trail = options.trail;
  return flow->Init(config, &bundle, retriever.get());
}

Status KioskCore::LoadOrShowOutOfOrder(const KioskOptions& options) {
  const Status loaded = Load(options);
  if (loaded.ok()) return loaded;
  out_of_order = loaded.error;
  // Nothing of a half-loaded bundle is kept: the flow of this state reads none of it.
  retriever.reset();
  bundle = Bundle{};
  flow = std::make_unique<Flow>();
  FlowConfig config;
  config.width = options.width;
  config.height = options.height;
  LoadLanguages(options, this, &config);
  return flow->InitOutOfOrder(config, out_of_order);
}

}  // namespace sketchmo::kiosk
