#include "runtime/transport/fastdds/peer_names.hpp"

#include <arpa/inet.h>
#include <fmt/format.h>
#include <netdb.h>
#include <tinyxml2.h>

#include <memory>
#include <optional>
#include <string_view>

#include "runtime/transport/fastdds/entities.hpp"

namespace barsim::dds::fastdds {
namespace {

bool is_ipv4(const char* text) {
  in_addr address{};
  return inet_pton(AF_INET, text, &address) == 1;
}

/// The first IPv4 address of a host name, if it has one now.
std::optional<std::string> ipv4_of(const char* name) {
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  if (getaddrinfo(name, nullptr, &hints, &found) != 0 || found == nullptr) return std::nullopt;
  const std::unique_ptr<addrinfo, decltype(&freeaddrinfo)> owned(found, freeaddrinfo);
  char text[INET_ADDRSTRLEN] = {};
  const auto* address = reinterpret_cast<const sockaddr_in*>(found->ai_addr);
  if (inet_ntop(AF_INET, &address->sin_addr, text, sizeof text) == nullptr) return std::nullopt;
  return std::string(text);
}

/// Resolves the named locators of one <initialPeersList>.
void resolve_list(tinyxml2::XMLElement& list, std::vector<std::string>& skipped) {
  tinyxml2::XMLElement* locator = list.FirstChildElement("locator");
  while (locator != nullptr) {
    tinyxml2::XMLElement* next = locator->NextSiblingElement("locator");
    tinyxml2::XMLElement* udpv4 = locator->FirstChildElement("udpv4");
    tinyxml2::XMLElement* address = udpv4 == nullptr ? nullptr : udpv4->FirstChildElement("address");
    const char* text = address == nullptr ? nullptr : address->GetText();
    if (text != nullptr && !is_ipv4(text)) {
      if (const std::optional<std::string> ip = ipv4_of(text)) {
        address->SetText(ip->c_str());
      } else {
        skipped.emplace_back(text);
        list.DeleteChild(locator);
      }
    }
    locator = next;
  }
}

/// Every <initialPeersList> under element, at any depth.
void resolve_under(tinyxml2::XMLElement& element, std::vector<std::string>& skipped) {
  for (tinyxml2::XMLElement* child = element.FirstChildElement(); child != nullptr;
       child = child->NextSiblingElement()) {
    if (std::string_view(child->Name()) == "initialPeersList") {
      resolve_list(*child, skipped);
    } else {
      resolve_under(*child, skipped);
    }
  }
}

}  // namespace

ResolvedPeers resolve_peer_names(const std::string& config_xml) {
  tinyxml2::XMLDocument document;
  if (document.Parse(config_xml.data(), config_xml.size()) != tinyxml2::XML_SUCCESS) {
    throw FastddsError(fmt::format("the Fast DDS configuration is not XML: {}", document.ErrorStr()));
  }
  ResolvedPeers resolved;
  if (tinyxml2::XMLElement* root = document.RootElement()) resolve_under(*root, resolved.skipped);
  tinyxml2::XMLPrinter printer;
  document.Print(&printer);
  resolved.config_xml = printer.CStr();
  return resolved;
}

}  // namespace barsim::dds::fastdds
