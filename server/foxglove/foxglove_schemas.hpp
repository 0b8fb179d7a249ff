#pragma once
// The message schemas Drift's Foxglove topics use, as JSON Schema text: the published
// Foxglove schemas (foxglove.Grid, SceneUpdate, PosesInFrame, FrameTransform, Log) with
// their field names and required fields, as far as Drift fills them, and drift.State, a
// plain object of numbers a Plot panel can draw.
#include <string>

namespace drift::foxglove {

enum class Schema { Grid, SceneUpdate, PosesInFrame, FrameTransform, Log, State };

const char* schema_name(Schema s);          // "foxglove.Grid"
const std::string& schema_text(Schema s);   // JSON Schema (draft 2020-12), one line

}  // namespace drift::foxglove
