#include "core/cli/output_file.hpp"

#include <filesystem>
#include <fstream>

#include "core/cli/commands.hpp"

namespace rotorlab::cli {

namespace fs = std::filesystem;

const char* const kPolicyHeaderStart = "/*\n * rotorlab policy header";
const char* const kReportStart = "| Configuration | Seeds |";
const char* const kSvgStart = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg ";

void check_replaceable(const std::string& path, const std::string& option, const std::string& kind,
                       const std::string& starts_with) {
  std::error_code error;
  const fs::file_status status = fs::symlink_status(path, error);
  if (error || status.type() == fs::file_type::not_found) return;
  const std::string refuse = option + " " + path + ": ";
  if (fs::is_directory(status)) throw CommandError(refuse + "is a folder; name the " + kind + " file to write");
  if (!fs::is_regular_file(status))
    throw CommandError(refuse + "is not a regular file (a link, device or pipe), which writing the " + kind +
                       " would replace; choose another name");
  std::ifstream in(path, std::ios::binary);
  std::string head(starts_with.size(), '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  if (!in || head != starts_with)
    throw CommandError(refuse + "already exists and is not a " + kind +
                       " that rotorlab wrote; remove it or choose another name (nothing was written)");
}

}  // namespace rotorlab::cli
