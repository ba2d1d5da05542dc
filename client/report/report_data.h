// graspd/client/report/report_data.h: a results database turned into the one JSON document the
// report page and the 3D viewer draw from.
//
// Document (format "graspd.report.v1"; every number SI):
//   database   the results file's name (for the `graspctl view` hints)
//   campaign   name, hash, source_path, created_at and the canonical settings
//   summary    summary.h's rows (success rate per object x style, metric means)
//   objects, styles   names in campaign order (the heat map's rows and columns)
//   trials     one per candidate outcome: id, object, style, outcome, metrics, ... and
//              has_scene (a viewer scene is embedded for it)
//   hand       the BH8's link shapes (hand_scene.h), once
//   meshes     object name -> surface mesh (object_scene.h), once per object
//   scenes     trial id -> {t_s[], links[sample][link] = X_WB, object[sample] = X_WO,
//              contact_count[], events[], planned: {contacts, links (X_OB at the joint
//              targets), joints}, real_contacts (when the database has them)}
// A trial's id is its work item's key (first 12 hex digits) and candidate index, "3f2a9c1b0d4e-0":
// the same on every machine and after `graspctl merge`, unlike the row number.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "client/result_store.h"

namespace graspd::client::report {

struct ReportOptions {
  // Scenes make most of a report's size (~1 kB per trajectory sample); beyond this many trials
  // the rest link to `graspctl view` instead of embedding theirs.
  std::size_t max_scenes = 200;
  std::optional<std::string> only_trial;  // one trial's scene only (view, render)
};

// @throws CommandError(kExitUsage) if only_trial names no trial of the database.
nlohmann::json BuildReportData(ResultStore& store, const ReportOptions& options);

// A string member, or "" (get_ref, not get<std::string>(): GCC 12 at -O3 reports a null
// dereference inside nlohmann's string conversion that cannot happen).
inline std::string StringField(const nlohmann::json& object, const char* key) {
  if (!object.is_object()) return {};
  auto found = object.find(key);
  if (found == object.end() || !found->is_string()) return {};
  return found->get_ref<const std::string&>();
}

// "3f2a9c1b0d4e-0".
std::string TrialId(const ResultRow& row);

// The id of the trial that `text` names: an id, an id's unique prefix, or "#N", the N-th trial
// (1-based) in report order. @throws CommandError(kExitUsage) listing a few ids if none.
std::string ResolveTrialId(const std::vector<ResultRow>& rows, const std::string& text);

}  // namespace graspd::client::report
