//! Random key sequences into the reducer (proptest): 10^4 sequences of up to 200 keys.
//! Invariants: no panic; the scenario stays valid (it survives a save/load round trip);
//! undoing every accepted edit returns the original scenario exactly. The alphabet holds
//! every key of the keymap except ':' and 'x' (the command bar can write files: it is
//! tested by the script tests) and 'w' (save).
#![cfg(feature = "tui")]

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use flexarm::scenario::Scenario;
use flexarm::tui::action::map_key;
use flexarm::tui::app::{App, Mode};
use flexarm::tui::update::update;
use proptest::prelude::*;

fn key() -> impl Strategy<Value = KeyEvent> {
    let codes = prop_oneof![
        Just(KeyCode::Tab),
        Just(KeyCode::BackTab),
        Just(KeyCode::Enter),
        Just(KeyCode::Esc),
        Just(KeyCode::Backspace),
        Just(KeyCode::Up),
        Just(KeyCode::Down),
        Just(KeyCode::PageUp),
        Just(KeyCode::PageDown),
        prop::sample::select(vec![
            'j', 'k', 'o', 'u', '?', '1', '2', '3', '4', '0', '5', '.', '-', 'e', '[', ']', ',',
            '"', 't', 'r', 'a', ' ',
        ])
        .prop_map(KeyCode::Char),
    ];
    (codes, prop::bool::weighted(0.05)).prop_map(|(c, ctrl)| {
        let ctrl = ctrl && c == KeyCode::Char('r');
        KeyEvent::new(
            c,
            if ctrl {
                KeyModifiers::CONTROL
            } else {
                KeyModifiers::NONE
            },
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 10_000, ..ProptestConfig::default() })]
    #[test]
    fn random_keys_keep_the_scenario_valid_and_undoable(keys in prop::collection::vec(key(), 0..200)) {
        let original = Scenario::default_scenario();
        let mut app = App::new(original.clone(), None);
        for k in keys {
            if let Some(a) = map_key(&app, k) {
                let _ = update(&mut app, a);
            }
            if app.quit {
                break;
            }
        }
        let text = app.scenario.to_toml_string();
        let back = Scenario::from_toml_str(&text, "fuzz");
        prop_assert!(back.is_ok(), "invalid scenario: {:?}", back.err());
        prop_assert_eq!(back.unwrap(), app.scenario.clone());
        // Undo everything.
        app.mode = Mode::Normal;
        app.quit = false;
        while !app.undo.is_empty() {
            let _ = update(&mut app, flexarm::tui::action::Action::Undo);
        }
        prop_assert_eq!(&app.scenario, &original);
    }
}
