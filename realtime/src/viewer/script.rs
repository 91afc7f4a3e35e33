//! Scripted input: a plain text file of timed inputs that drive the viewer through the same
//! handlers as a person's keys, mouse and panel (see `docs/viewer.md`).
//!
//! One command per line; `#` starts a comment. Commands run at the start of a frame, in order,
//! until one that takes frames (`wait`, `key`) or writes a file (`save`, `screenshot`); the
//! frame is then drawn with every change so far, so a `save` or `screenshot` right after a
//! `set` shows the change, and the commands after it run at the next frame.
//!
//! ```text
//! wait FRAMES               draw FRAMES frames with no input
//! key K [hold FRAMES]       press K (T W A S D Space Escape), hold it FRAMES frames (default 1), release
//! mouse DX DY               move the mouse by (DX, DY) pixels (turns the camera while captured)
//! wheel N                   N wheel steps, positive = up (closer)
//! set PANEL.FIELD VALUE     set a panel value by name, e.g. set lighting.shading flat
//! save FRAME.png            "Save frame": FRAME.png and FRAME.toml
//! screenshot PATH           the window as shown, panel included (PNG)
//! screenshot-frame PATH     the frame as shown (a debug view, or a display of the reference
//!                           panel), without the panel (PNG)
//! pointer X Y               put the pixel readout at frame pixel (X, Y)
//! idle [MAX_FRAMES]         draw frames until background work (the reference panel's render)
//!                           is done; an error after MAX_FRAMES (default 3000)
//! quit                      stop after this frame (also at the end of the script)
//! ```

use std::path::{Path, PathBuf};

use super::controls::Key;

/// One scripted input.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Draw this many frames with no input.
    Wait(u32),
    /// Press a key, hold it this many frames (at least 1), release it.
    Key(Key, u32),
    /// Relative mouse motion in pixels.
    Mouse(f64, f64),
    /// Wheel steps (positive = up).
    Wheel(i32),
    /// Set a panel value: `PANEL.FIELD` and the value text.
    Set(String, String),
    /// Save the frame (PNG, with the scene file beside it).
    Save(PathBuf),
    /// Write the window's contents as shown.
    Screenshot(PathBuf),
    /// Write the frame as shown, without the panel.
    FrameShot(PathBuf),
    /// Put the pixel readout at a frame pixel.
    Pointer(u32, u32),
    /// Draw frames until background work is done, at most this many.
    Idle(u32),
    /// Stop after this frame.
    Quit,
}

/// A script line that does not parse.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}:{line}: {message}")]
pub struct ScriptError {
    /// The script file.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

/// A parsed script with its position.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Script {
    commands: Vec<Command>,
    next: usize,
    /// Frames left before the next command runs.
    blocked: u32,
    /// A key held by the running `key` command, released when `blocked` runs out.
    holding: Option<Key>,
    /// The running `idle`: frames it may still wait, and its limit.
    idle: Option<(u32, u32)>,
}

const USAGE: &str = "expected one of: wait FRAMES | key T|W|A|S|D|Space|Escape|V|R|F12 [hold FRAMES] | mouse DX DY | wheel N | set PANEL.FIELD VALUE | save FRAME.png | screenshot PATH | screenshot-frame PATH | pointer X Y | idle [MAX_FRAMES] | quit";
const KEYS: &str = "T W A S D Space Escape V R F12";
/// Frames `idle` waits at most without a count.
pub const IDLE_FRAMES: u32 = 3000;

impl Script {
    /// Reads and parses a script file.
    pub fn load(path: &Path) -> Result<Script, ScriptError> {
        let text = std::fs::read_to_string(path).map_err(|e| ScriptError {
            file: path.display().to_string(),
            line: 0,
            message: format!("cannot read the script: {e}"),
        })?;
        Script::parse(&path.display().to_string(), &text)
    }

    /// Parses script text (`file` names it in errors).
    pub fn parse(file: &str, text: &str) -> Result<Script, ScriptError> {
        let mut commands = vec![];
        for (i, raw) in text.lines().enumerate() {
            let line = raw.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            let err = |message: String| ScriptError { file: file.to_string(), line: i + 1, message };
            let (word, rest) = line.split_once(char::is_whitespace).map_or((line, ""), |(w, r)| (w, r.trim()));
            let args: Vec<&str> = rest.split_whitespace().collect();
            let frames = |s: &str| s.parse::<u32>().map_err(|_| err(format!("{s:?} is not a frame count (0, 1, 2, …)")));
            let number = |s: &str| s.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| err(format!("{s:?} is not a number")));
            let command = match (word.to_ascii_lowercase().as_str(), args.as_slice()) {
                ("wait", [n]) => Command::Wait(frames(n)?),
                ("key", [k]) => Command::Key(Key::parse(k).ok_or_else(|| err(format!("unknown key {k:?}: {KEYS}")))?, 1),
                ("key", [k, hold, n]) if hold.eq_ignore_ascii_case("hold") => {
                    let key = Key::parse(k).ok_or_else(|| err(format!("unknown key {k:?}: {KEYS}")))?;
                    Command::Key(key, frames(n)?.max(1))
                }
                ("mouse", [dx, dy]) => Command::Mouse(number(dx)?, number(dy)?),
                ("wheel", [n]) => Command::Wheel(n.parse::<i32>().map_err(|_| err(format!("{n:?} is not a whole number of wheel steps")))?),
                ("set", [name, _, ..]) => {
                    let value = rest[name.len()..].trim();
                    if !name.contains('.') {
                        return Err(err(format!("{name:?}: expected PANEL.FIELD, e.g. lighting.shading")));
                    }
                    Command::Set(name.to_string(), value.to_string())
                }
                ("save", [_, ..]) => Command::Save(PathBuf::from(rest)),
                ("screenshot", [_, ..]) => Command::Screenshot(PathBuf::from(rest)),
                ("screenshot-frame", [_, ..]) => Command::FrameShot(PathBuf::from(rest)),
                ("pointer", [x, y]) => {
                    let px = |s: &str| s.parse::<u32>().map_err(|_| err(format!("{s:?} is not a pixel coordinate (0, 1, 2, …)")));
                    Command::Pointer(px(x)?, px(y)?)
                }
                ("idle", []) => Command::Idle(IDLE_FRAMES),
                ("idle", [n]) => Command::Idle(frames(n)?),
                ("quit", []) => Command::Quit,
                _ => return Err(err(format!("cannot read {line:?}: {USAGE}"))),
            };
            commands.push(command);
        }
        Ok(Script { commands, ..Default::default() })
    }

    /// The commands.
    pub fn commands(&self) -> &[Command] {
        &self.commands
    }

    /// Whether every command has run.
    pub fn finished(&self) -> bool {
        self.next >= self.commands.len() && self.blocked == 0 && self.holding.is_none() && self.idle.is_none()
    }

    /// The inputs of the next frame, in order, with no background work running (see
    /// [`Script::step_with`]).
    pub fn step(&mut self) -> Vec<Step> {
        self.step_with(false)
    }

    /// The inputs of the next frame, in order. A held key comes back as [`Step::Release`] once
    /// its frames have passed; a running `idle` holds the script while `busy` (background work
    /// is running), and gives [`Step::IdleTimeout`] when it has waited its frames.
    pub fn step_with(&mut self, busy: bool) -> Vec<Step> {
        let mut out = vec![];
        if let Some((left, limit)) = self.idle {
            if busy {
                if left == 0 {
                    self.idle = None;
                    return vec![Step::IdleTimeout(limit)];
                }
                self.idle = Some((left - 1, limit));
                return out;
            }
            self.idle = None;
        }
        if self.blocked > 0 {
            self.blocked -= 1;
            if self.blocked > 0 {
                return out;
            }
        }
        if let Some(k) = self.holding.take() {
            out.push(Step::Release(k));
        }
        while let Some(c) = self.commands.get(self.next).cloned() {
            self.next += 1;
            match c {
                Command::Wait(n) => {
                    if n > 0 {
                        self.blocked = n;
                        return out;
                    }
                }
                Command::Key(k, n) => {
                    out.push(Step::Press(k));
                    self.holding = Some(k);
                    self.blocked = n;
                    return out;
                }
                Command::Idle(n) => {
                    // Background work starts with this frame's changes: look at it from the next.
                    self.idle = Some((n, n));
                    return out;
                }
                c @ (Command::Save(_) | Command::Screenshot(_) | Command::FrameShot(_)) => {
                    // A file shows the frame drawn with everything before it: the commands
                    // after it wait for the next frame.
                    out.push(Step::Run(c));
                    return out;
                }
                other => out.push(Step::Run(other)),
            }
        }
        out
    }
}

/// What the script does at the start of a frame.
#[derive(Clone, Debug, PartialEq)]
pub enum Step {
    /// A key goes down.
    Press(Key),
    /// A held key goes up.
    Release(Key),
    /// Any other command.
    Run(Command),
    /// An `idle` waited this many frames and background work is still running.
    IdleTimeout(u32),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn script_parses_every_command() {
        let s = Script::parse(
            "s",
            "# a comment\n\nwait 3\nkey T\nkey w hold 5  # walk\nmouse 10 -2.5\nwheel -3\nset light.red.position 1, 2, 3\nsave out/f.png\nscreenshot shot.png\nquit\n",
        )
        .unwrap();
        assert_eq!(
            s.commands(),
            &[
                Command::Wait(3),
                Command::Key(Key::T, 1),
                Command::Key(Key::W, 5),
                Command::Mouse(10.0, -2.5),
                Command::Wheel(-3),
                Command::Set("light.red.position".into(), "1, 2, 3".into()),
                Command::Save("out/f.png".into()),
                Command::Screenshot("shot.png".into()),
                Command::Quit,
            ]
        );
    }

    #[test]
    fn script_errors_name_file_and_line() {
        for (text, line, needle) in [
            ("wait x", 1, "frame count"),
            ("\nkey Q", 2, "unknown key"),
            ("wait 1\n\nfly 3", 3, "cannot read"),
            ("set shading flat", 1, "PANEL.FIELD"),
            ("mouse 1", 1, "cannot read"),
            ("wheel 1.5", 1, "whole number"),
        ] {
            let e = Script::parse("x.txt", text).unwrap_err();
            assert_eq!(e.line, line, "{text:?}: {e}");
            assert!(e.to_string().contains(needle) && e.to_string().starts_with("x.txt:"), "{text:?}: {e}");
        }
    }

    #[test]
    fn script_idle_holds_while_busy_and_times_out() {
        let mut s = Script::parse("s", "idle 2\nwheel 1\nidle 1\nquit").unwrap();
        assert_eq!(s.step_with(true), vec![]);
        assert_eq!(s.step_with(true), vec![], "busy: held");
        assert_eq!(s.step_with(false), vec![Step::Run(Command::Wheel(1))], "done: the script goes on");
        assert_eq!(s.step_with(true), vec![]);
        assert_eq!(s.step_with(true), vec![Step::IdleTimeout(1)]);
        // An `idle` on the last line still waits.
        let mut last = Script::parse("s", "idle 5").unwrap();
        assert_eq!(last.step_with(true), vec![]);
        assert!(!last.finished(), "waiting");
        assert_eq!(last.step_with(false), vec![]);
        assert!(last.finished());
        let parsed = Script::parse("s", "idle\nscreenshot-frame a b.png\npointer 3 40\nkey f12").unwrap();
        assert_eq!(
            parsed.commands(),
            &[Command::Idle(IDLE_FRAMES), Command::FrameShot("a b.png".into()), Command::Pointer(3, 40), Command::Key(Key::F12, 1)]
        );
        assert!(Script::parse("s", "pointer -1 2").is_err());
    }

    #[test]
    fn script_steps_hold_keys_and_wait_frames() {
        let mut s = Script::parse("s", "key W hold 2\nwheel 1\nwait 2\nsave a.png\nscreenshot b.png\nquit").unwrap();
        assert_eq!(s.step(), vec![Step::Press(Key::W)]);
        assert_eq!(s.step(), vec![]);
        assert_eq!(s.step(), vec![Step::Release(Key::W), Step::Run(Command::Wheel(1))]);
        assert_eq!(s.step(), vec![]);
        assert!(!s.finished());
        assert_eq!(s.step(), vec![Step::Run(Command::Save("a.png".into()))]);
        assert_eq!(s.step(), vec![Step::Run(Command::Screenshot("b.png".into()))]);
        assert!(!s.finished());
        assert_eq!(s.step(), vec![Step::Run(Command::Quit)]);
        assert!(s.finished());
        assert_eq!(s.step(), vec![]);
    }
}
