/**
 * Named index sets of MediaPipe's 468-vertex canonical face (the landmark network's order).
 * x > 0 is the subject's left (the viewer's right when facing the face), y is up, +z faces the viewer.
 */
export const LIPS_OUTER_UPPER = [61, 185, 40, 39, 37, 0, 267, 269, 270, 409, 291];
export const LIPS_OUTER_LOWER = [61, 146, 91, 181, 84, 17, 314, 405, 321, 375, 291];
export const LIPS_INNER_UPPER = [78, 191, 80, 81, 82, 13, 312, 311, 310, 415, 308];
export const LIPS_INNER_LOWER = [78, 95, 88, 178, 87, 14, 317, 402, 318, 324, 308];

/** Subject's left eye (x > 0): outer corner 263, inner corner 362. */
export const LEFT_EYE_UPPER = [263, 466, 388, 387, 386, 385, 384, 398, 362];
export const LEFT_EYE_LOWER = [263, 249, 390, 373, 374, 380, 381, 382, 362];
/** Subject's right eye (x < 0): outer corner 33, inner corner 133. */
export const RIGHT_EYE_UPPER = [33, 246, 161, 160, 159, 158, 157, 173, 133];
export const RIGHT_EYE_LOWER = [33, 7, 163, 144, 145, 153, 154, 155, 133];

/** Subject's left brow, upper and lower edges, outer to inner. */
export const LEFT_BROW_UPPER = [300, 293, 334, 296, 336];
export const LEFT_BROW_LOWER = [276, 283, 282, 295, 285];

/** Lower jaw line (the part of the face oval carried by the jaw), right to left. */
export const JAW_LINE = [172, 136, 150, 149, 176, 148, 152, 377, 400, 378, 379, 365, 397];
/** Upper face oval points that the jaw never moves. */
export const UPPER_OVAL = [132, 93, 234, 127, 162, 21, 54, 103, 67, 109, 10, 338, 297, 332, 284, 251, 389, 356, 454, 323, 361];

export const LEFT_MOUTH_CORNER = 291;
export const NOSE_TIP = 1;
export const LEFT_NOSE_WING = [327, 358, 294, 278, 279, 331];
export const LEFT_CHEEK = 425;
export const CHIN = 152;
