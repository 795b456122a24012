#pragma once
// Each message type's IDL, as an MCAP omgidl schema: its file with every file it includes inlined
// (generated from idl/ at build time by cmake/IdlSchemas.cmake).

#include <string>
#include <string_view>

namespace tritonz::recording {

// "tritonz::msg::PilotCommand" -> its IDL text; nullptr for a name that is not one of ours.
const std::string* idl_schema(std::string_view type_name);

}  // namespace tritonz::recording
