#include "viewer/input_queue.hpp"

#include <algorithm>
#include <set>

namespace attitude::viewer {

void InputQueue::push(const InputEvent& e) {
    if (e.kind == InputEvent::Kind::Cursor && !waiting_.empty() &&
        waiting_.back().kind == InputEvent::Kind::Cursor) {
        waiting_.back() = e;  // only where the cursor ended up matters
        return;
    }
    if (waiting_.size() >= kCapacity) {
        // A window that is not drawn for a long time (a debugger, a stalled
        // driver): lose motion, never what was typed or clicked.
        const auto droppable =
            std::find_if(waiting_.begin(), waiting_.end(), [](const InputEvent& w) {
                return w.kind == InputEvent::Kind::Cursor || w.kind == InputEvent::Kind::Scroll ||
                       (w.kind == InputEvent::Kind::Key && w.action == InputEvent::kRepeat);
            });
        if (droppable != waiting_.end())
            waiting_.erase(droppable);
        else if (e.kind != InputEvent::Kind::Key && e.kind != InputEvent::Kind::Char &&
                 e.kind != InputEvent::Kind::Button)
            return;
        else
            waiting_.pop_front();
    }
    waiting_.push_back(e);
}

std::vector<InputEvent> InputQueue::take_frame() {
    std::vector<InputEvent> frame;
    std::set<int> keys_changed;  // keys with a press or release in this frame
    bool editing_key_pressed = false;
    bool only_motion = true;  // nothing but cursor moves and wheel so far
    while (!waiting_.empty()) {
        const InputEvent& e = waiting_.front();
        bool last = false;
        switch (e.kind) {
            case InputEvent::Kind::Cursor:
            case InputEvent::Kind::Scroll:
                break;
            case InputEvent::Kind::Char:
                if (editing_key_pressed) return frame;
                only_motion = false;
                break;
            case InputEvent::Kind::Key:
                // ImGui reads the state of the editing keys and modifiers;
                // a printable key's press and release may share a frame (its
                // character is what a field reads, the shortcuts read the
                // events themselves).
                // A key pressed as an editing key (Ctrl+A) is one until it
                // is released, whatever its release's mods say (Ctrl is
                // often up first). ImGui reads the modifiers' state once a
                // frame, after its events: a modifier's change after an
                // editing key's press waits, or ImGui would read Ctrl+A as A.
                if (e.action != InputEvent::kRepeat) {
                    const bool modifier = is_modifier_key(e.code);
                    const bool editing = !modifier && (e.action == InputEvent::kPress
                                                           ? is_editing_key(e.code, e.mods)
                                                           : held_as_editing_.count(e.code) > 0);
                    if (modifier || editing) {
                        if (modifier && editing_key_pressed) return frame;
                        if (!keys_changed.insert(e.code).second) return frame;
                    }
                    if (editing && e.action == InputEvent::kPress) {
                        editing_key_pressed = true;
                        held_as_editing_.insert(e.code);
                    } else if (e.action == InputEvent::kRelease) {
                        held_as_editing_.erase(e.code);
                    }
                }
                only_motion = false;
                break;
            case InputEvent::Kind::Button:
                // A press may follow the moves that brought the cursor to
                // it; a release comes first, after the moves of its drag
                // were drawn.
                if (e.action == InputEvent::kRelease ? !frame.empty() : !only_motion) return frame;
                last = true;
                break;
        }
        frame.push_back(e);
        waiting_.pop_front();
        if (last) break;
    }
    return frame;
}

bool InputQueue::is_double_click(const InputEvent& press, double seconds) {
    if (press.kind != InputEvent::Kind::Button || press.action != InputEvent::kPress) return false;
    if (press.code < 0 || press.code >= 8) return false;
    double& last = last_press_time_[press.code];
    const bool is_double = press.time - last <= seconds;
    // A third quick click starts a new pair, as desktops count them.
    last = is_double ? -1e9 : press.time;
    return is_double;
}

}  // namespace attitude::viewer
