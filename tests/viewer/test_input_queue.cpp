// The viewer's input queue (src/viewer/input_queue.hpp): what reaches each
// frame when the frames are slower than the typing. A frame sees at most one
// press or release of each key and button, characters before the editing
// keys that follow them, a button transition as its last event and a
// release as its first: so ImGui 1.86, which reads key and button *states*,
// sees every press.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "viewer/input_queue.hpp"

namespace attitude::viewer {
namespace {

constexpr int kBackspace = 259, kEnter = 257, kTab = 258, kLeftCtrl = 341, kKey3 = '3', kKey0 = '0',
              kKeyA = 'A';
constexpr int kPress = InputEvent::kPress, kRelease = InputEvent::kRelease,
              kRepeat = InputEvent::kRepeat;

InputEvent key(int k, int action, int mods = 0) {
    return InputEvent::key(k, 0, action, mods, 0);
}
void type(InputQueue& q, int k, char c) {
    q.push(key(k, kPress));
    q.push(InputEvent::character(static_cast<unsigned char>(c), 0));
    q.push(key(k, kRelease));
}

// Plays the frames as ImGui 1.86 would read them: a key's state each frame,
// a press counted when it is down now and was up before.
struct ImGuiLikeReader {
    bool down[512] = {};
    int presses[512] = {};
    int presses_with_ctrl[512] =
        {};  // seen pressed in a frame that ends with Ctrl down (io.KeyCtrl)
    std::string text;
    int frames = 0;
    void frame(const std::vector<InputEvent>& events) {
        bool was[512];
        std::copy(std::begin(down), std::end(down), was);
        for (const InputEvent& e : events) {
            if (e.kind == InputEvent::Kind::Key && e.action != kRepeat)
                down[e.code] = e.action == kPress;
            if (e.kind == InputEvent::Kind::Char) text += char(e.code);
        }
        for (int k = 0; k < 512; ++k)
            if (down[k] && !was[k]) {
                ++presses[k];
                if (down[kLeftCtrl]) ++presses_with_ctrl[k];
                if (k == kBackspace && !text.empty())
                    text.pop_back();  // after the frame's characters, as InputText
            }
        ++frames;
    }
    void drain(InputQueue& q) {
        while (!q.empty())
            frame(q.take_frame());
    }
};

TEST(InputQueue, EightQuickBackspacesBetweenTwoFramesAreEightPresses) {
    InputQueue q;
    for (int i = 0; i < 8; ++i) {
        q.push(key(kBackspace, kPress));
        q.push(key(kBackspace, kRelease));
    }
    ImGuiLikeReader reader;
    reader.drain(q);
    EXPECT_EQ(reader.presses[kBackspace], 8);
    EXPECT_EQ(reader.frames, 16);  // a press and a release each need a frame
}

TEST(InputQueue, WhatWasTypedBetweenFramesIsTypedInOrder) {
    // "30", Backspace, "5": "35" (a Backspace read after the "5" would leave "3").
    InputQueue q;
    type(q, kKey3, '3');
    type(q, kKey0, '0');
    q.push(key(kBackspace, kPress));
    q.push(key(kBackspace, kRelease));
    type(q, '5', '5');
    ImGuiLikeReader reader;
    reader.drain(q);
    EXPECT_EQ(reader.text, "35");
}

TEST(InputQueue, CharactersAndTheirOwnKeysShareAFrame) {
    // Typing ordinary characters costs no extra frames: "30" is two frames
    // (the second press of no key repeats), not six.
    InputQueue q;
    type(q, kKey3, '3');
    type(q, kKey0, '0');
    const auto first = q.take_frame();
    ASSERT_EQ(first.size(), 6u);
    EXPECT_TRUE(q.empty());
}

TEST(InputQueue, AButtonPressEndsItsFrameAndAReleaseStartsOne) {
    InputQueue q;
    q.push(InputEvent::cursor(10, 20, 0));
    q.push(InputEvent::button(0, kPress, 0, 0));
    type(q, kKey3, '3');  // into the field the click activated
    q.push(InputEvent::cursor(30, 20, 0));
    q.push(InputEvent::button(0, kRelease, 0, 0));
    const auto a = q.take_frame();
    ASSERT_EQ(a.size(), 2u);  // the move that brought the cursor there, and the press
    EXPECT_EQ(a[1].kind, InputEvent::Kind::Button);
    const auto b = q.take_frame();  // what followed the press, with the field active
    ASSERT_EQ(b.size(), 4u);
    EXPECT_EQ(b[0].kind, InputEvent::Kind::Key);
    EXPECT_EQ(b[3].kind, InputEvent::Kind::Cursor);
    const auto c = q.take_frame();  // the release alone, after the drag's last move was drawn
    ASSERT_EQ(c.size(), 1u);
    EXPECT_EQ(c[0].action, kRelease);
    EXPECT_TRUE(q.empty());
}

TEST(InputQueue, KeysBeforeAClickAreReadWithTheOldFocus) {
    InputQueue q;
    q.push(key(kEnter, kPress));
    q.push(InputEvent::button(0, kPress, 0, 0));
    EXPECT_EQ(q.take_frame().size(), 1u);
    EXPECT_EQ(q.take_frame()[0].kind, InputEvent::Kind::Button);
}

TEST(InputQueue, CtrlIsHeldThroughTheClickItModifies) {
    InputQueue q;
    q.push(key(kLeftCtrl, kPress));
    q.push(InputEvent::button(0, kPress, 2, 0));
    q.push(InputEvent::button(0, kRelease, 2, 0));
    q.push(key(kLeftCtrl, kRelease));
    std::vector<std::vector<InputEvent>> frames;
    while (!q.empty())
        frames.push_back(q.take_frame());
    ASSERT_EQ(frames.size(), 4u);
    EXPECT_EQ(frames[1][0].kind, InputEvent::Kind::Button);
    EXPECT_EQ(frames[3][0].code, kLeftCtrl);
}

TEST(InputQueue, TwoClicksInOneFrameAreTwoClicksAndADoubleClick) {
    InputQueue q;
    for (int i = 0; i < 2; ++i) {
        q.push(InputEvent::button(0, kPress, 0, 5.00 + 0.1 * i));
        q.push(InputEvent::button(0, kRelease, 0, 5.05 + 0.1 * i));
    }
    int presses = 0, doubles = 0;
    while (!q.empty())
        for (const InputEvent& e : q.take_frame())
            if (e.kind == InputEvent::Kind::Button && e.action == kPress)
                ++presses, doubles += q.is_double_click(e);
    EXPECT_EQ(presses, 2);
    EXPECT_EQ(doubles, 1);
}

TEST(InputQueue, SlowClicksAndAThirdQuickClickAreNotDoubleClicks) {
    InputQueue q;
    EXPECT_FALSE(q.is_double_click(InputEvent::button(0, kPress, 0, 1.0)));
    EXPECT_FALSE(q.is_double_click(InputEvent::button(0, kPress, 0, 1.5)));  // half a second later
    EXPECT_TRUE(q.is_double_click(InputEvent::button(0, kPress, 0, 1.7)));
    EXPECT_FALSE(
        q.is_double_click(InputEvent::button(0, kPress, 0, 1.8)));  // a third: a new pair begins
    EXPECT_FALSE(q.is_double_click(InputEvent::button(1, kPress, 0, 1.85)));  // another button
}

TEST(InputQueue, CursorMovesInARowAreOneAndRepeatsAreNotTransitions) {
    InputQueue q;
    for (int i = 0; i < 100; ++i)
        q.push(InputEvent::cursor(i, i, 0));
    EXPECT_EQ(q.size(), 1u);
    q.push(key(kTab, kPress));
    q.push(key(kTab, kRepeat));
    q.push(key(kTab, kRepeat));
    q.push(key(kTab, kRelease));
    const auto a = q.take_frame();
    ASSERT_EQ(a.size(), 4u);  // the move, the press and its repeats (the shortcuts step with them)
    EXPECT_EQ(a[0].x, 99);
    EXPECT_EQ(q.take_frame().size(), 1u);  // the release
}

TEST(InputQueue, AFullQueueLosesMotionNeverAKeystroke) {
    InputQueue q;
    for (std::size_t i = 0; i < InputQueue::kCapacity + 50; ++i) {
        q.push(key(kKeyA, kRepeat));
        if (i % 10 == 0) q.push(InputEvent::character('a', 0));
    }
    EXPECT_LE(q.size(), InputQueue::kCapacity);
    std::size_t chars = 0;
    while (!q.empty())
        for (const InputEvent& e : q.take_frame())
            chars += e.kind == InputEvent::Kind::Char;
    EXPECT_EQ(chars, (InputQueue::kCapacity + 50 + 9) / 10);
}

TEST(InputQueue, CtrlAIsReadWithCtrlDownHoweverItsEventsFallIntoFrames) {
    // xdotool's ctrl+a: Ctrl down, A down (mods Ctrl), Ctrl up, A up (no
    // mods: Ctrl is already up). ImGui reads io.KeyCtrl once a frame, after
    // the frame's events, so the A press must end a frame with Ctrl still
    // down, and the A release is a transition of a key held as an editing
    // key, whatever its own mods say.
    const auto ctrl_a = [](InputQueue& q, bool ctrl_alone_first) {
        ImGuiLikeReader reader;
        q.push(key(kLeftCtrl, kPress));
        // An idle viewer wakes on the first event and takes the Ctrl press
        // alone (the rest arrive while that frame is drawn).
        if (ctrl_alone_first) reader.frame(q.take_frame());
        q.push(key(kKeyA, kPress, 0x2));
        q.push(key(kLeftCtrl, kRelease, 0x2));
        q.push(key(kKeyA, kRelease));
        reader.drain(q);
        return reader;
    };
    for (const bool alone : {false, true}) {
        InputQueue q;
        const ImGuiLikeReader reader = ctrl_a(q, alone);
        EXPECT_EQ(reader.presses[kKeyA], 1)
            << (alone ? "Ctrl in a frame of its own" : "all in one go");
        EXPECT_EQ(reader.presses_with_ctrl[kKeyA], 1)
            << (alone ? "Ctrl in a frame of its own" : "all in one go");
        EXPECT_FALSE(reader.down[kKeyA]);
        EXPECT_FALSE(reader.down[kLeftCtrl]);
    }
}

TEST(InputQueue, CtrlShortcutsAreEditingKeys) {
    EXPECT_TRUE(is_editing_key(kBackspace, 0));
    EXPECT_TRUE(is_editing_key(kKeyA, 0x2));   // Ctrl+A selects all in a field
    EXPECT_FALSE(is_editing_key(kKeyA, 0x1));  // Shift+A types "A"
    EXPECT_FALSE(is_editing_key(kKey3, 0));
}

}  // namespace
}  // namespace attitude::viewer
