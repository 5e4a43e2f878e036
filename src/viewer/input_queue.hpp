// The viewer's input, queued: every key, character, button, cursor and wheel
// event as the window system delivered it, handed to the frames in order and
// in portions Dear ImGui 1.86 can see without losing any.
//
// Why: ImGui 1.86 keeps the *state* of each key and button (io.KeysDown,
// io.MouseDown) and reads presses as "down now, up last frame". A press and
// its release between two frames (a quick Backspace at 5 fps, xdotool's
// keys) would leave it up in both and be lost; two clicks in one frame would
// be one. So a frame takes at most one transition of each editing key,
// modifier and button, and the rest waits for the next frame; a modifier's
// change waits after an editing key's press (ImGui reads Ctrl's state, not
// the press's mods). Characters are typed before a
// frame's editing keys are applied (ImGui's InputText reads its characters
// first), so a character after Backspace, Delete or an arrow waits too. A
// button transition is a frame's last event, so that what it activates (a
// text field) has the next events; a release is its frame's first event, so
// that the cursor moves before it are seen as a drag first.
//
// GLFW-free: the codes are GLFW's, but only compared (tests/viewer/
// test_input_queue.cpp runs it on the CPU).
#pragma once

#include <cstddef>
#include <deque>
#include <set>
#include <vector>

namespace attitude::viewer {

struct InputEvent {
    enum class Kind { Key, Char, Button, Cursor, Scroll };
    Kind kind = Kind::Key;
    int code = 0;         // the key (GLFW_KEY_*), the character (a code point) or the button
    int scancode = 0;     // keys
    int action = 0;       // keys and buttons: 0 release, 1 press, 2 repeat (GLFW's values)
    int mods = 0;         // keys and buttons: GLFW_MOD_*
    double x = 0, y = 0;  // cursor position, or scroll offsets
    double time = 0;      // seconds, when the window system delivered it

    static constexpr int kRelease = 0, kPress = 1, kRepeat = 2;
    static InputEvent key(int key, int scancode, int action, int mods, double time) {
        return {Kind::Key, key, scancode, action, mods, 0, 0, time};
    }
    static InputEvent character(unsigned codepoint, double time) {
        return {Kind::Char, int(codepoint), 0, 0, 0, 0, 0, time};
    }
    static InputEvent button(int button, int action, int mods, double time) {
        return {Kind::Button, button, 0, action, mods, 0, 0, time};
    }
    static InputEvent cursor(double x, double y, double time) {
        return {Kind::Cursor, 0, 0, 0, 0, x, y, time};
    }
    static InputEvent scroll(double dx, double dy, double time) {
        return {Kind::Scroll, 0, 0, 0, 0, dx, dy, time};
    }
};

class InputQueue {
  public:
    // Consecutive cursor moves are one (the last position); past this many
    // waiting events the oldest cursor moves and repeats are dropped first,
    // never a press, release or character.
    static constexpr std::size_t kCapacity = 4096;

    void push(const InputEvent& e);
    // The events of the next frame, in order, by the rules above; empty when
    // nothing waits.
    std::vector<InputEvent> take_frame();
    bool empty() const { return waiting_.empty(); }
    std::size_t size() const { return waiting_.size(); }

    // Whether a button press is the second of a double click: within
    // `seconds` of the last press of the same button, by delivery time (at a
    // few frames a second, frame times say nothing of how quick the clicks
    // were). Call for each press a frame takes, in order.
    bool is_double_click(const InputEvent& press, double seconds = 0.30);

  private:
    std::deque<InputEvent> waiting_;
    std::set<int> held_as_editing_;  // keys taken pressed as editing keys, not yet released
    double last_press_time_[8] = {-1e9, -1e9, -1e9, -1e9, -1e9, -1e9, -1e9, -1e9};
};

// Whether a key edits text as a key rather than as the character it types:
// GLFW's keys from Escape (256) up are Backspace, Delete, Enter, Tab, the
// arrows, Home, End and the function keys; below it the printable keys.
inline bool is_editing_key(int key, int mods) {
    constexpr int kEscape = 256, kModControl = 0x2, kModAlt = 0x4, kModSuper = 0x8;
    return key >= kEscape || (mods & (kModControl | kModAlt | kModSuper)) != 0;
}

// Shift, Control, Alt and Super, left and right (GLFW 340 to 347).
inline bool is_modifier_key(int key) {
    return key >= 340 && key <= 347;
}

}  // namespace attitude::viewer
