// Every scenario field is spelt once, in the field table of
// src/core/scenario.cpp; what else names the fields is checked against it
// here, so that a field added there and forgotten elsewhere fails a test:
// the fuzz dictionary (tests/fuzz/scenario.dict: its JSON name and its --set
// key) and the field list of docs/scenarios.md (a table row naming it).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/scenario.hpp"

namespace attitude {
namespace {

std::string read(const std::string& relative) {
    std::ifstream in(std::string(ATTITUDE_SOURCE_DIR) + "/" + relative, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

// The fields of the table, not the shorthands and groups override_keys adds.
std::vector<std::string> table_fields() {
    std::vector<std::string> out;
    for (const std::string& key : override_keys()) {
        if (key == "keys" || key == "observer_arc" || key == "roundoff" || key == "background" ||
            key == "size")
            continue;
        out.push_back(key);
    }
    return out;
}

TEST(ScenarioSchema, EveryFieldIsInTheFuzzDictionary) {
    const std::string dict = read("tests/fuzz/scenario.dict");
    ASSERT_FALSE(dict.empty());
    for (const std::string& key : table_fields()) {
        const std::string leaf = key.substr(key.rfind('.') + 1);
        EXPECT_NE(dict.find("\"" + key + "=\""), std::string::npos)
            << key << ": its --set spelling";
        EXPECT_NE(dict.find("\"\\\"" + leaf + "\\\":\""), std::string::npos)
            << key << ": its JSON name";
    }
}

TEST(ScenarioSchema, EveryFieldHasARowInDocsScenarios) {
    const std::string doc = read("docs/scenarios.md");
    ASSERT_FALSE(doc.empty());
    for (const std::string& key : table_fields()) {
        // A row of the field table starts "| `KEY`" (or lists it after a comma).
        const bool row = doc.find("| `" + key + "`") != std::string::npos ||
                         doc.find(", `" + key + "` |") != std::string::npos;
        EXPECT_TRUE(row) << key << " has no row in docs/scenarios.md";
    }
}

}  // namespace
}  // namespace attitude
