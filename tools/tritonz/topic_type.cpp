// tritonz topic type TOPIC: the IDL type of a contract topic, and with --sample its fields as a
// default sample: what `topic pub` fills in for the fields it is not given. Offline: no discovery.
#include <iostream>

#include "context.hpp"

namespace tritonz::cli {

void add_topic_type(CLI::App& topic, Context& ctx) {
    auto* cmd = topic.add_subcommand("type", "the IDL type of a topic (offline)");
    auto name = std::make_shared<std::string>();
    auto sample = std::make_shared<bool>(false);
    cmd->add_option("topic", *name, "topic name, e.g. pilot/command")->required()->check(checks::not_an_option());
    cmd->add_flag("--sample", *sample, "also print every field with its default value (what `topic pub` leaves out is this)");
    cmd->callback([&ctx, name, sample] {
        const AnyTopic* t = topic_or_explain(ctx, *name);
        if (t == nullptr) {
            return;
        }
        std::cout << t->type_name() << "\n";
        if (*sample) {
            std::cout << t->render_values("{}", false) << "\n";
        }
    });
}

}  // namespace tritonz::cli
