//! The alarm horn: a steady 800 Hz tone while the safety system sounds it,
//! through rodio behind the cargo feature `horn` (it needs ALSA's
//! `libasound2-dev` at build time). Without the feature, or without an audio
//! device, the strobe (the banner's flash and the lamp's in the scene) is
//! the horn; the window never fails for want of sound.

#[cfg(feature = "horn")]
pub struct Horn {
    _sink: rodio::MixerDeviceSink,
    player: rodio::Player,
    on: bool,
}

#[cfg(feature = "horn")]
impl Horn {
    /// The default output device's horn; `None` (with a note on stderr) when
    /// there is none.
    pub fn open() -> Option<Self> {
        use rodio::source::{SineWave, Source};
        match rodio::DeviceSinkBuilder::open_default_sink() {
            Ok(sink) => {
                let player = rodio::Player::connect_new(sink.mixer());
                player.pause();
                player.append(SineWave::new(800.0).amplify(0.25));
                Some(Self {
                    _sink: sink,
                    player,
                    on: false,
                })
            }
            Err(e) => {
                eprintln!("gangway-sim: no audio output ({e}); the alarm horn is the visual strobe only");
                None
            }
        }
    }

    pub fn set(&mut self, on: bool) {
        if on != self.on {
            self.on = on;
            if on {
                self.player.play();
            } else {
                self.player.pause();
            }
        }
    }
}

#[cfg(not(feature = "horn"))]
pub struct Horn;

#[cfg(not(feature = "horn"))]
impl Horn {
    /// No audio in this build: the strobe is the horn.
    pub fn open() -> Option<Self> {
        None
    }
    pub fn set(&mut self, _on: bool) {}
}
