#pragma once
// Where a process finds the profiles and configs it ships with, when nothing names them. An
// installed binary (the Debian package: /usr/bin) takes /usr/share/tritonz for profiles and
// /etc/tritonz for configs, which the administrator edits; a binary in a build tree takes the
// source tree's deploy/, so a fresh build runs without installing anything.

#include <string>

namespace tritonz {

// A shipped QoS profiles file by name ("lan", "tether"), e.g. /usr/share/tritonz/profiles/lan.xml.
std::string shipped_profile(const std::string& name);
// A shipped config file by name ("propulsion.yaml"), e.g. /etc/tritonz/propulsion.yaml.
std::string shipped_config(const std::string& file);

}  // namespace tritonz
