// scene_docs.cc: magfilt-scene-docs writes docs/scenes.md from scene.proto: every field of
// a scene with its type, unit, allowed range, default (the (spec) options) and its comment.
//   magfilt-scene-docs DESCRIPTORS            markdown to stdout
//   magfilt-scene-docs DESCRIPTORS --check F  exit 1 when F differs or a field is undocumented
// DESCRIPTORS: protoc --include_imports --include_source_info --descriptor_set_out of
// scene.proto (the build makes it: proto/CMakeLists.txt).
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <google/protobuf/descriptor.h>
#include <google/protobuf/descriptor.pb.h>

#include "core/model/scene_spec.h"
#include "magfilt/v1/scene.pb.h"

namespace {

namespace pb = google::protobuf;
using magfilt::v1::FieldSpec;

// a comment as one line, '|' escaped for the table.
std::string one_line(const std::string& c) {
  std::string out;
  bool space = false;
  for (char ch : c) {
    if (ch == '\n' || ch == ' ' || ch == '\t') {
      space = !out.empty();
      continue;
    }
    if (space) out += ' ';
    space = false;
    if (ch == '|') out += '\\';
    out += ch;
  }
  return out;
}

std::string type_name(const pb::FieldDescriptor& f) {
  std::string t = f.message_type() ? f.message_type()->name()
                  : f.enum_type()  ? f.enum_type()->name()
                                   : f.type_name();
  return f.is_repeated() ? "repeated " + t : t;
}

class Writer {
 public:
  explicit Writer(const pb::DescriptorPool& pool) : pool_(pool) {}

  std::string run() {
    const pb::Descriptor* scene = pool_.FindMessageTypeByName("magfilt.v1.Scene");
    if (!scene) throw std::runtime_error("magfilt.v1.Scene not in the descriptor set");
    o_ << "# Scene reference\n\n"
       << "Every field of a scene (`proto/magfilt/v1/scene.proto`): type, SI unit, allowed range\n"
       << "and what 0 (the unset value) stands for. Ranges are checked when a job is submitted\n"
       << "(`path: must be in ... (got ...)`); a range with a condition is checked only then.\n"
       << "Generated from the proto's `(spec)` field options and comments by\n"
       << "`docs/make_scenes.sh`; do not edit by hand (a test fails when it is out of date).\n\n"
       << "Ranges: `[a, b]` includes both ends, `(a, b]` excludes a; a bound may be another "
          "field.\n\n";
    message(*scene, "");
    std::set<const pb::EnumDescriptor*> done;
    o_ << "## Enumerations\n\n";
    for (const pb::EnumDescriptor* e : enums_) {
      if (!done.insert(e).second) continue;
      o_ << "### " << e->name() << "\n\n| value | meaning |\n|---|---|\n";
      for (int i = 0; i < e->value_count(); ++i) {
        pb::SourceLocation loc;
        std::string c;
        if (e->value(i)->GetSourceLocation(&loc)) c = loc.trailing_comments + loc.leading_comments;
        o_ << "| `" << e->value(i)->name() << "` | " << one_line(c) << " |\n";
      }
      o_ << "\n";
    }
    return o_.str();
  }

  const std::vector<std::string>& problems() const { return problems_; }

 private:
  // the leading comment; a field without one continues the comment of the field on the
  // line right above it (a group such as x_m, y_m).
  std::string comment(const pb::Descriptor& d, int i) {
    pb::SourceLocation loc;
    if (d.field(i)->GetSourceLocation(&loc) && !loc.leading_comments.empty())
      return loc.leading_comments;
    if (i > 0) {
      pb::SourceLocation prev;
      if (d.field(i - 1)->GetSourceLocation(&prev) && prev.end_line + 1 == loc.start_line)
        return comment(d, i - 1);
    }
    return "";
  }

  void message(const pb::Descriptor& d, const std::string& prefix) {
    // the compiled descriptor carries the (spec) options as typed extensions (naming
    // v1::Scene here also links its generated code into this binary)
    const pb::Descriptor* compiled =
        magfilt::v1::Scene::descriptor()->file()->pool()->FindMessageTypeByName(d.full_name());
    pb::SourceLocation loc;
    std::string title = prefix.empty() ? "Scene" : prefix;
    o_ << "## `" << title << "` (" << d.name() << ")\n\n";
    if (d.GetSourceLocation(&loc) && !loc.leading_comments.empty())
      o_ << one_line(loc.leading_comments) << "\n\n";
    o_ << "| field | type | unit | range | 0 means | checked when | description |\n"
       << "|---|---|---|---|---|---|---|\n";
    std::vector<std::pair<const pb::Descriptor*, std::string>> subs;
    for (int i = 0; i < d.field_count(); ++i) {
      const pb::FieldDescriptor& f = *d.field(i);
      const std::string path = prefix.empty() ? f.name() : prefix + "." + f.name();
      const std::string c = comment(d, i);
      if (c.empty()) problems_.push_back(path + ": no comment in scene.proto");
      const FieldSpec* s =
          compiled ? magfilt::spec::of(*compiled->FindFieldByName(f.name())) : nullptr;
      const bool number = !f.message_type() && !f.enum_type() &&
                          f.cpp_type() != pb::FieldDescriptor::CPPTYPE_BOOL &&
                          f.cpp_type() != pb::FieldDescriptor::CPPTYPE_STRING;
      if (number && (!s || s->unit().empty()))
        problems_.push_back(path + ": a number without (spec).unit");
      o_ << "| `" << path << "` | " << type_name(f) << " | " << (s ? s->unit() : "") << " | "
         << (s ? magfilt::spec::range_text(*s) : "") << " | "
         << (s ? magfilt::spec::default_text(*s) : "") << " | " << (s ? s->applies_when() : "")
         << " | " << one_line(c) << " |\n";
      if (f.message_type())
        subs.emplace_back(f.message_type(), f.is_repeated() ? path + "[i]" : path);
      if (f.enum_type()) enums_.push_back(f.enum_type());
    }
    o_ << "\n";
    for (const auto& [m, p] : subs) message(*m, p);
  }

  const pb::DescriptorPool& pool_;
  std::ostringstream o_;
  std::vector<const pb::EnumDescriptor*> enums_;
  std::vector<std::string> problems_;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 && !(argc == 4 && std::string(argv[2]) == "--check")) {
    std::cerr << "usage: magfilt-scene-docs DESCRIPTORS [--check docs/scenes.md]\n";
    return 2;
  }
  pb::FileDescriptorSet set;
  std::ifstream in(argv[1], std::ios::binary);
  if (!in || !set.ParseFromIstream(&in)) {
    std::cerr << "magfilt-scene-docs: cannot read " << argv[1] << "\n";
    return 2;
  }
  pb::DescriptorPool pool;
  for (const auto& file : set.file()) {
    if (!pool.BuildFile(file)) {
      std::cerr << "magfilt-scene-docs: cannot build " << file.name() << "\n";
      return 2;
    }
  }
  Writer w(pool);
  const std::string md = w.run();
  for (const auto& p : w.problems()) std::cerr << "magfilt-scene-docs: " << p << "\n";
  if (argc == 2) {
    std::cout << md;
    return w.problems().empty() ? 0 : 1;
  }
  std::ifstream doc(argv[3]);
  std::stringstream have;
  have << doc.rdbuf();
  if (have.str() != md) {
    std::cerr << "magfilt-scene-docs: " << argv[3]
              << " differs from scene.proto: regenerate it with docs/make_scenes.sh\n";
    return 1;
  }
  return w.problems().empty() ? 0 : 1;
}
