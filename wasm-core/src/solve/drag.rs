//! Direct manipulation (Lewis & Anjyo 2010, survey Eq 4.1): the smallest weight change that moves
//! pinned surface points where the user put them.
