//! The sea a plant moves in: its force terms (wind, waves, a user's own) composed and summed
//! at each RK4 stage, with their channels (see [`super::force`]).

use super::force::{ForceTerm, LoadChannel, StagePoint};
use super::waves::Waves;
use super::wind::Wind;

/// The sea a simulation's plant moves in: its wind, its waves and any terms of the user's,
/// summed at every stage. Each part is optional; an empty sea is no sea (a simulation without
/// one never calls it).
#[derive(Debug, Clone, Default)]
pub struct Sea {
    wind: Option<Wind>,
    waves: Option<Waves>,
    custom: Vec<Box<dyn ForceTerm>>,
    channels: Vec<LoadChannel>,
    values: Vec<f64>,
    recorded: [f64; 3],
}

/// The most channels a [`Sea`] may have (the size of a [`SeaSample`]).
pub const MAX_SEA_CHANNELS: usize = 16;

/// The sea's channel values of one step, as a step record carries them (in
/// [`Sea::channels`] order; the first `len` values are meaningful).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeaSample {
    /// The values.
    pub values: [f64; MAX_SEA_CHANNELS],
    /// How many there are.
    pub len: usize,
}

impl Sea {
    /// A sea without any term.
    pub fn new() -> Self {
        Self::default()
    }

    fn add_channels(&mut self, channels: &[LoadChannel]) {
        assert!(
            self.channels.len() + channels.len() <= MAX_SEA_CHANNELS,
            "a sea has at most {MAX_SEA_CHANNELS} channels"
        );
        self.channels.extend_from_slice(channels);
        self.values.resize(self.channels.len(), 0.0);
    }

    /// The sea with the wind `wind` (WORLD §7); its channels come first.
    pub fn with_wind(mut self, wind: Wind) -> Self {
        assert!(self.wind.is_none() && self.waves.is_none() && self.custom.is_empty());
        self.add_channels(wind.channels());
        self.wind = Some(wind);
        self
    }

    /// The sea with the waves `waves` (WORLD §8); their channels after the wind's.
    pub fn with_waves(mut self, waves: Waves) -> Self {
        assert!(self.waves.is_none() && self.custom.is_empty());
        self.add_channels(waves.channels());
        self.waves = Some(waves);
        self
    }

    /// The sea with a term of the user's, its channels after those before it (at most
    /// [`MAX_SEA_CHANNELS`] in all: more panic).
    pub fn with_term(mut self, term: Box<dyn ForceTerm>) -> Self {
        self.add_channels(term.channels());
        self.custom.push(term);
        self
    }

    /// Whether it has no term.
    pub fn is_empty(&self) -> bool {
        self.wind.is_none() && self.waves.is_none() && self.custom.is_empty()
    }

    /// The wind, if any.
    pub fn wind(&self) -> Option<&Wind> {
        self.wind.as_ref()
    }

    /// The waves, if any.
    pub fn waves(&self) -> Option<&Waves> {
        self.waves.as_ref()
    }

    /// Every term's channels: the wind's, the waves', the user's terms' in order.
    pub fn channels(&self) -> &[LoadChannel] {
        &self.channels
    }

    /// The channels' values at the last recorded stage (see [`Sea::load`]).
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The channels' values as a step record carries them.
    pub fn sample(&self) -> SeaSample {
        let mut values = [0.0; MAX_SEA_CHANNELS];
        values[..self.values.len()].copy_from_slice(&self.values);
        SeaSample {
            values,
            len: self.values.len(),
        }
    }

    /// The summed load at the last recorded stage (see [`Sea::load`]).
    pub fn recorded_load(&self) -> [f64; 3] {
        self.recorded
    }

    /// Every term fresh for RK4 steps of `h`.
    pub fn start(&mut self, h: f64) {
        if let Some(w) = &mut self.wind {
            w.start(h);
        }
        if let Some(w) = &mut self.waves {
            w.start(h);
        }
        for term in &mut self.custom {
            term.start(h);
        }
        self.values.fill(0.0);
        self.recorded = [0.0; 3];
    }

    /// The summed load at `point` (wind + waves + the user's terms, in that order); with
    /// `record`, the channels' values are kept as [`Sea::values`] (the simulator records the
    /// first stage of a controller period).
    #[inline(always)]
    pub fn load(&mut self, point: &StagePoint, record: bool) -> [f64; 3] {
        let mut total = [0.0; 3];
        let mut at = 0;
        let mut add = |load: [f64; 3]| {
            for (t, l) in total.iter_mut().zip(load) {
                *t += l;
            }
        };
        if let Some(w) = &mut self.wind {
            add(w.load(point));
            if record {
                let n = w.channels().len();
                w.record(&mut self.values[at..at + n]);
                at += n;
            }
        }
        if let Some(w) = &mut self.waves {
            add(w.load(point));
            if record {
                let n = w.channels().len();
                w.record(&mut self.values[at..at + n]);
                at += n;
            }
        }
        for term in &mut self.custom {
            add(term.load(point));
            if record {
                let n = term.channels().len();
                term.record(&mut self.values[at..at + n]);
                at += n;
            }
        }
        if record {
            self.recorded = total;
        }
        total
    }
}
