//! SVG figures of scenes and slices.
