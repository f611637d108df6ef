// Reads an SDFormat file with libsdformat and prints, as one JSON object,
// its verdict (the errors of sdf::Root::Load) and, when it loads, the world
// pose of every link of every model at the zero configuration:
//   {"ok": true, "models": {"NAME": {"LINK": [x, y, z, qw, qx, qy, qz]}}}
// Nested models' links are named with their scope ("inner::link").
// Usage: sdf_libsdformat FILE [MODEL_PATH]...  (folders for model:// URIs)
#include <sdf/sdf.hh>

#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

static std::string quote(const std::string &s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out + "\"";
}

static std::string pose_json(const ignition::math::Pose3d &p) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "[%.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g]",
                p.Pos().X(), p.Pos().Y(), p.Pos().Z(), p.Rot().W(), p.Rot().X(),
                p.Rot().Y(), p.Rot().Z());
  return buf;
}

// Links of `model` (and its nested models) placed in the world, with
// `world_model` the world pose of `model`'s frame.
static bool links(const sdf::Model *model, const ignition::math::Pose3d &world_model,
                  const std::string &prefix, std::ostringstream &out, bool &first,
                  std::string &error) {
  for (uint64_t i = 0; i < model->LinkCount(); ++i) {
    const sdf::Link *link = model->LinkByIndex(i);
    ignition::math::Pose3d p;
    auto errs = link->SemanticPose().Resolve(p, "__model__");
    if (!errs.empty()) {
      error = errs[0].Message();
      return false;
    }
    out << (first ? "" : ", ") << quote(prefix + link->Name()) << ": "
        << pose_json(world_model * p);
    first = false;
  }
  for (uint64_t i = 0; i < model->ModelCount(); ++i) {
    const sdf::Model *nested = model->ModelByIndex(i);
    ignition::math::Pose3d p;
    auto errs = nested->SemanticPose().Resolve(p, "__model__");
    if (!errs.empty()) {
      error = errs[0].Message();
      return false;
    }
    if (!links(nested, world_model * p, prefix + nested->Name() + "::", out, first, error)) {
      return false;
    }
  }
  return true;
}

int main(int argc, char **argv) {
  if (argc < 2) {
    std::cerr << "usage: sdf_libsdformat FILE [MODEL_PATH]...\n";
    return 2;
  }
  sdf::ParserConfig config;
  for (int i = 2; i < argc; ++i) {
    config.AddURIPath("model://", argv[i]);
  }
  sdf::Console::Instance()->SetQuiet(true);
  sdf::Root root;
  sdf::Errors errors = root.Load(argv[1], config);
  if (!errors.empty()) {
    std::cout << "{\"ok\": false, \"errors\": [";
    for (size_t i = 0; i < errors.size(); ++i) {
      std::cout << (i ? ", " : "") << quote(errors[i].Message());
    }
    std::cout << "]}\n";
    return 0;
  }
  std::ostringstream out;
  out << "{\"ok\": true, \"models\": {";
  bool first_model = true;
  auto add = [&](const sdf::Model *m, const ignition::math::Pose3d &x) -> bool {
    std::ostringstream body;
    bool first = true;
    std::string error;
    if (!links(m, x, "", body, first, error)) {
      std::cout << "{\"ok\": false, \"errors\": [" << quote(error) << "]}\n";
      return false;
    }
    out << (first_model ? "" : ", ") << quote(m->Name()) << ": {" << body.str() << "}";
    first_model = false;
    return true;
  };
  if (const sdf::Model *m = root.Model()) {
    if (!add(m, m->RawPose())) return 0;
  }
  for (uint64_t w = 0; w < root.WorldCount(); ++w) {
    const sdf::World *world = root.WorldByIndex(w);
    for (uint64_t i = 0; i < world->ModelCount(); ++i) {
      const sdf::Model *m = world->ModelByIndex(i);
      ignition::math::Pose3d p;
      auto errs = m->SemanticPose().Resolve(p, "world");
      if (!errs.empty()) {
        std::cout << "{\"ok\": false, \"errors\": [" << quote(errs[0].Message()) << "]}\n";
        return 0;
      }
      if (!add(m, p)) return 0;
    }
  }
  out << "}}\n";
  std::cout << out.str();
  return 0;
}
