//! What one robot perceives in one time step, laid out for the rule engine.
//!
//! Values are `f64`s indexed by the vocabulary's ids: a bool is 0 or 1, an
//! enum value is its index in declaration order. Tracks are rows of track
//! attribute values, nearest first: the engine picks the first matching
//! track as a rule's witness, so this order makes the witness the nearest.
//! A percept is allocated once and refilled every step.

use alloc::{vec, vec::Vec};

/// One robot's perceived state.
#[derive(Clone, Debug, PartialEq)]
pub struct Percept {
    /// Own sensor values, by sensor id.
    pub sensors: Vec<f64>,
    tracks: Vec<f64>,
    stride: usize,
    /// The number of tracks (kept, so that the engine does not divide).
    n_tracks: usize,
}

impl Percept {
    /// An empty percept for `n_sensors` sensors and tracks of `n_attrs`
    /// attributes, with room for `track_capacity` tracks before it grows.
    pub fn new(n_sensors: usize, n_attrs: usize, track_capacity: usize) -> Self {
        Percept {
            sensors: vec![0.0; n_sensors],
            tracks: Vec::with_capacity(n_attrs * track_capacity),
            stride: n_attrs,
            n_tracks: 0,
        }
    }

    /// The number of attributes per track.
    pub fn stride(&self) -> usize {
        self.stride
    }

    /// The number of tracks.
    pub fn n_tracks(&self) -> usize {
        self.n_tracks
    }

    /// Track `i`'s attribute values.
    pub fn track(&self, i: usize) -> &[f64] {
        &self.tracks[i * self.stride..(i + 1) * self.stride]
    }

    /// All tracks' values, row after row.
    pub fn track_values(&self) -> &[f64] {
        &self.tracks
    }

    /// Removes every track, keeping the memory.
    pub fn clear_tracks(&mut self) {
        self.tracks.clear();
        self.n_tracks = 0;
    }

    /// Appends a track; `values` must hold one value per attribute.
    pub fn push_track(&mut self, values: &[f64]) {
        assert_eq!(
            values.len(),
            self.stride,
            "a track needs one value per attribute"
        );
        self.tracks.extend_from_slice(values);
        self.n_tracks += 1;
    }

    /// Sorts the tracks by attribute `attr` ascending (stable), e.g. by range
    /// to put the nearest first. Allocates nothing for up to 32 tracks.
    pub fn sort_tracks_by(&mut self, attr: usize) {
        let n = self.n_tracks();
        let s = self.stride;
        // Insertion sort of rows in place: tracks are few and nearly sorted.
        for i in 1..n {
            let mut j = i;
            while j > 0 && self.tracks[(j - 1) * s + attr] > self.tracks[j * s + attr] {
                for k in 0..s {
                    self.tracks.swap((j - 1) * s + k, j * s + k);
                }
                j -= 1;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tracks_are_rows_and_sort_stably() {
        let mut p = Percept::new(3, 2, 4);
        p.push_track(&[3.0, 1.0]);
        p.push_track(&[1.0, 2.0]);
        p.push_track(&[3.0, 3.0]);
        p.push_track(&[0.5, 4.0]);
        p.sort_tracks_by(0);
        assert_eq!(p.n_tracks(), 4);
        assert_eq!(p.track_values(), &[0.5, 4.0, 1.0, 2.0, 3.0, 1.0, 3.0, 3.0]);
        p.clear_tracks();
        assert_eq!(p.n_tracks(), 0);
    }
}
