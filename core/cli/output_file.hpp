#pragma once
// Files a command writes where the user says (--out, --markdown, --figure): an atomic
// write puts a new file in place of whatever the name held, so a name is written only
// when it is free or holds an earlier output of the same kind. A checkpoint, a link,
// a device or someone's own file under that name is refused with the reason.
#include <string>

namespace rotorlab::cli {

// `option` names the flag in the message ("--out"); `kind` is what the command writes
// ("policy header") and `starts_with` how every such file begins.
void check_replaceable(const std::string& path, const std::string& option, const std::string& kind,
                       const std::string& starts_with);

// How the files rotorlab writes begin (for check_replaceable).
extern const char* const kPolicyHeaderStart;
extern const char* const kSvgStart;
extern const char* const kReportStart;

}  // namespace rotorlab::cli
