// Where a loaded model sits in object space: the one spelling for the
// scenario's model.placement and the glTF loader's option.
#pragma once

namespace attitude {

enum class ModelPlacement {
    Fit,  // "fit": centred at its bounds' centre and scaled uniformly into [-1, 1], the chapter's
          // object space
    AsAuthored,  // "as-authored": the file's own coordinates
};

}  // namespace attitude
