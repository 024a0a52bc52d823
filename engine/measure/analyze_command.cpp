#include "measure/analyze_command.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "measure/measure_all.hpp"
#include "measure/measure_settings.hpp"
#include "measure/packing_io.hpp"

namespace jamlab::measure {

namespace {

nlohmann::json read_json_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open for reading");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(path + ": not valid JSON: " + e.what());
  }
}

MeasureSettings settings_for(const std::filesystem::path& dir, const std::string& settings_path) {
  if (!settings_path.empty()) return parse_measure_settings(read_json_file(settings_path));
  const std::filesystem::path result = dir / "result.json";
  if (!std::filesystem::exists(result)) return parse_measure_settings(nullptr);
  const nlohmann::json r = read_json_file(result.string());
  if (r.is_object() && r.contains("job") && r["job"].is_object() && r["job"].contains("measure")) {
    return parse_measure_settings(r["job"]["measure"]);
  }
  return parse_measure_settings(nullptr);
}

}  // namespace

int run_analyze(const std::string& run_dir, const std::string& settings_path, std::ostream& out) {
  const std::filesystem::path dir(run_dir);
  const MeasureSettings settings = settings_for(dir, settings_path);
  Packing packing = read_extxyz((dir / "final.extxyz").string()).packing;
  read_contacts_csv((dir / "contacts.csv").string(), packing);
  out << measure_all(packing, settings).dump(2) << '\n';
  return 0;
}

}  // namespace jamlab::measure
