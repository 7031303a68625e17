//! Golden outputs: every command of `tests/golden/commands.txt` is run again and its standard
//! output, standard error and files are compared with what hevis wrote before the typed-model
//! refactor (`scripts/record_golden.sh`). They must be byte-identical, except where a line
//! declares columns that the current version no longer writes (`| drop=A,B`, documented in
//! `docs/columns.md`): then the remaining columns must agree cell by cell, and the metadata
//! that names the columns (command line, canonical spec, its hash, manifests) must be the old
//! one with exactly those columns taken out. A line may also declare `add=C,D` (after `drop=...`,
//! separated by a space): columns a later version writes that the old one did not (they are
//! taken out of the new output before the comparison, and the new spec hash must be the hash
//! of the new spec; a column description that only grew, naming choices added since, counts as
//! the old one). A line that declares `| superset` is a command
//! whose output gained columns (`hevis optimize` now writes every column of its model): every
//! old column must be there with the same cells (numbers compared as numbers, so `0` and `0.0`
//! agree), and every old metadata entry but the command line and spec, which name the new
//! columns, must be unchanged.

use sha2::{Digest, Sha256};

/// A column's description may grow (a choice column naming the choices added since, such as
/// the isolator's `smc-bl` and `smc-st`): where the new description starts with the old one,
/// the new schema takes the old text before the comparison.
fn extended_descriptions_as_old(old: &serde_json::Value, new: &mut serde_json::Value) {
    let (Some(old), Some(serde_json::Value::Object(new))) =
        (old.get("properties"), new.get_mut("properties"))
    else {
        return;
    };
    for (name, property) in new.iter_mut() {
        let was = old.get(name).and_then(|p| p.get("description")).cloned();
        if let (Some(serde_json::Value::String(was)), Some(serde_json::Value::String(now))) =
            (was, property.get_mut("description"))
        {
            if now.starts_with(was.as_str()) {
                *now = was;
            }
        }
    }
}
use std::collections::BTreeMap;
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

/// One line of `commands.txt`.
struct Entry {
    name: String,
    commands: Vec<Vec<String>>,
    dropped: Vec<String>,
    added: Vec<String>,
    superset: bool,
}

fn entries() -> Vec<Entry> {
    let text = std::fs::read_to_string(golden_dir().join("commands.txt")).expect("commands.txt");
    text.lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|line| {
            let (name, rest) = line.split_once(": ").expect("name: arguments");
            let (commands, annotation) = match rest.split_once('|') {
                Some((c, a)) => (c, a.trim()),
                None => (rest, ""),
            };
            let list = |prefix: &str| -> Vec<String> {
                annotation
                    .split_whitespace()
                    .find_map(|part| part.strip_prefix(prefix))
                    .map(|list| list.split(',').map(|c| c.trim().to_string()).collect())
                    .unwrap_or_default()
            };
            let (dropped, added) = (list("drop="), list("add="));
            let commands = commands
                .split(";;")
                .map(|c| c.split_whitespace().map(String::from).collect())
                .collect();
            Entry {
                name: name.to_string(),
                commands,
                dropped,
                added,
                superset: annotation == "superset",
            }
        })
        .collect()
}

/// Runs an entry in a fresh directory; returns every output by its golden file name.
fn run(entry: &Entry) -> BTreeMap<String, Vec<u8>> {
    let dir = tempfile::tempdir().expect("temporary directory");
    let binary = assert_cmd::cargo::cargo_bin("hevis");
    let (mut stdout, mut stderr) = (Vec::new(), Vec::new());
    for args in &entry.commands {
        // Run as `hevis`, as the recording did, so a recorded command line does not depend on
        // where the binary lives.
        let out = std::process::Command::new(&binary)
            .arg0("hevis")
            .args(args)
            .current_dir(dir.path())
            .output()
            .expect("hevis runs");
        assert!(
            out.status.success(),
            "{}: {args:?} failed: {}",
            entry.name,
            String::from_utf8_lossy(&out.stderr)
        );
        stdout.extend(out.stdout);
        stderr.extend(out.stderr);
    }
    let mut outputs = BTreeMap::new();
    for (suffix, bytes) in [("stdout", stdout), ("stderr", stderr)] {
        if !bytes.is_empty() {
            outputs.insert(format!("{}.{suffix}", entry.name), bytes);
        }
    }
    collect(dir.path(), dir.path(), &entry.name, &mut outputs);
    outputs
}

fn collect(root: &Path, dir: &Path, name: &str, outputs: &mut BTreeMap<String, Vec<u8>>) {
    for item in std::fs::read_dir(dir).expect("readable directory") {
        let path = item.expect("directory entry").path();
        let lock = path
            .file_name()
            .is_some_and(|n| n.to_string_lossy().ends_with(".lock"));
        if path.is_dir() {
            collect(root, &path, name, outputs);
        } else if lock {
            // A shard's lock file (`.F.lock`, holding its writer's process id) stays beside it
            // by design and differs from run to run: not an output.
        } else {
            let relative = path.strip_prefix(root).expect("inside the run directory");
            let flat = relative.to_string_lossy().replace('/', "__");
            let bytes = std::fs::read(&path).expect("readable output");
            if !bytes.is_empty() {
                outputs.insert(format!("{name}.{flat}"), bytes);
            }
        }
    }
}

/// The golden files of an entry.
fn golden(entry: &Entry) -> BTreeMap<String, Vec<u8>> {
    let prefix = format!("{}.", entry.name);
    std::fs::read_dir(golden_dir())
        .expect("golden directory")
        .map(|item| item.expect("directory entry").path())
        .filter_map(|path| {
            let file = path.file_name()?.to_string_lossy().to_string();
            file.starts_with(&prefix)
                .then(|| (file, std::fs::read(&path).expect("readable golden file")))
        })
        .collect()
}

fn split_csv_line(line: &str) -> Vec<String> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(line.as_bytes());
    reader
        .records()
        .next()
        .map(|r| r.expect("a CSV record").iter().map(String::from).collect())
        .unwrap_or_default()
}

/// A CSV table whose new version lacks the `dropped` columns: every other cell must agree.
fn compare_csv(file: &str, old: &str, new: &str, dropped: &[String], added: &[String]) {
    let (mut old_lines, mut new_lines) = (old.lines(), new.lines());
    let old_header = split_csv_line(old_lines.next().expect("a header"));
    let new_header = split_csv_line(new_lines.next().expect("a header"));
    let kept: Vec<&String> = old_header.iter().filter(|c| !dropped.contains(c)).collect();
    let new_kept: Vec<usize> = (0..new_header.len())
        .filter(|&k| !added.contains(&new_header[k]))
        .collect();
    assert_eq!(
        kept,
        new_kept.iter().map(|&k| &new_header[k]).collect::<Vec<_>>(),
        "{file}: the new header without {added:?} is not the old one without {dropped:?}"
    );
    for d in dropped {
        assert!(old_header.contains(d), "{file}: {d} was not a column");
    }
    for a in added {
        assert!(new_header.contains(a), "{file}: {a} is not a new column");
    }
    let columns: Vec<usize> = new_kept
        .iter()
        .map(|&k| &new_header[k])
        .map(|c| {
            old_header
                .iter()
                .position(|o| o == c)
                .expect("common column")
        })
        .collect();
    let (old_rows, new_rows): (Vec<&str>, Vec<&str>) = (old_lines.collect(), new_lines.collect());
    assert_eq!(old_rows.len(), new_rows.len(), "{file}: row count");
    for (r, (o, n)) in old_rows.iter().zip(&new_rows).enumerate() {
        let (o, n) = (split_csv_line(o), split_csv_line(n));
        let expected: Vec<&String> = columns.iter().map(|&c| &o[c]).collect();
        assert_eq!(
            expected,
            new_kept.iter().map(|&k| &n[k]).collect::<Vec<_>>(),
            "{file}: row {r} differs on the common columns"
        );
    }
}

/// A table that gained columns: every old column, by name, must hold the same cells.
fn compare_csv_superset(file: &str, old: &str, new: &str) {
    let (mut old_lines, mut new_lines) = (old.lines(), new.lines());
    let old_header = split_csv_line(old_lines.next().expect("a header"));
    let new_header = split_csv_line(new_lines.next().expect("a header"));
    let columns: Vec<usize> = old_header
        .iter()
        .map(|c| {
            new_header
                .iter()
                .position(|n| n == c)
                .unwrap_or_else(|| panic!("{file}: column {c} is gone"))
        })
        .collect();
    let (old_rows, new_rows): (Vec<&str>, Vec<&str>) = (old_lines.collect(), new_lines.collect());
    assert_eq!(old_rows.len(), new_rows.len(), "{file}: row count");
    for (r, (o, n)) in old_rows.iter().zip(&new_rows).enumerate() {
        let (o, n) = (split_csv_line(o), split_csv_line(n));
        let found: Vec<&String> = columns.iter().map(|&c| &n[c]).collect();
        assert_eq!(
            o.iter().collect::<Vec<_>>(),
            found,
            "{file}: row {r} differs on the old columns"
        );
    }
}

/// JSON values equal as a reader sees them: numbers by value (`0` is `0.0`).
fn same_json(a: &serde_json::Value, b: &serde_json::Value) -> bool {
    match (a, b) {
        (serde_json::Value::Number(x), serde_json::Value::Number(y)) => x.as_f64() == y.as_f64(),
        _ => a == b,
    }
}

/// An MCAP file whose messages gained keys: old metadata (but the command line and spec),
/// channels and every old key of every message unchanged.
fn compare_mcap_superset(file: &str, old: &[u8], new: &[u8]) {
    let (old, new) = (read_mcap(old), read_mcap(new));
    for (key, value) in &old.metadata {
        if ["command_line", "spec", "spec_hash"].contains(&key.as_str()) {
            continue;
        }
        assert_eq!(new.metadata.get(key), Some(value), "{file}: metadata {key}");
    }
    let topics = |m: &Mcap| {
        m.channels
            .iter()
            .map(|c| (c.0.clone(), c.1.clone()))
            .collect::<Vec<_>>()
    };
    assert_eq!(topics(&old), topics(&new), "{file}: channels");
    assert_eq!(old.messages.len(), new.messages.len(), "{file}: messages");
    for (k, (o, n)) in old.messages.iter().zip(&new.messages).enumerate() {
        assert_eq!(
            (&o.0, o.1),
            (&n.0, n.1),
            "{file}: message {k}'s topic and time"
        );
        for (key, value) in &o.2 {
            let found = n.2.get(key);
            assert!(
                found.is_some_and(|v| same_json(value, v)),
                "{file}: message {k}: {key} was {value}, is {found:?}"
            );
        }
    }
}

/// The old canonical spec `hevis V;model=M;name=spec;...;design=D;columns=A,B` without the
/// dropped inputs and columns.
fn spec_without(spec: &str, dropped: &[String]) -> String {
    spec.split(';')
        .filter(|part| {
            !part
                .split_once('=')
                .is_some_and(|(key, _)| dropped.iter().any(|d| d == key))
        })
        .map(|part| match part.strip_prefix("columns=") {
            Some(list) => format!(
                "columns={}",
                list.split(',')
                    .filter(|c| !dropped.iter().any(|d| d == c))
                    .collect::<Vec<_>>()
                    .join(",")
            ),
            None => part.to_string(),
        })
        .collect::<Vec<_>>()
        .join(";")
}

/// The old command line without the dropped inputs' ` --flag value` pairs.
fn command_line_without(line: &str, dropped: &[String]) -> String {
    let words: Vec<&str> = line.split(' ').collect();
    let flags: Vec<String> = dropped
        .iter()
        .map(|d| format!("--{}", d.replace('_', "-")))
        .collect();
    let mut kept = Vec::new();
    let mut k = 0;
    while k < words.len() {
        if flags.iter().any(|f| f == words[k]) {
            k += 2;
        } else {
            kept.push(words[k]);
            k += 1;
        }
    }
    kept.join(" ")
}

fn sha256(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The records of an MCAP file that hevis writes: metadata, schemas by channel, messages.
struct Mcap {
    metadata: BTreeMap<String, String>,
    channels: Vec<(String, String, String)>,
    messages: Vec<(String, u64, serde_json::Map<String, serde_json::Value>)>,
}

fn read_mcap(bytes: &[u8]) -> Mcap {
    let mut metadata = BTreeMap::new();
    for record in mcap::read::LinearReader::new(bytes).expect("an MCAP file") {
        if let mcap::records::Record::Metadata(m) = record.expect("a record") {
            metadata = m.metadata;
        }
    }
    let mut channels = Vec::new();
    let mut messages = Vec::new();
    for message in mcap::MessageStream::new(bytes).expect("an MCAP file") {
        let message = message.expect("a message");
        let schema = message.channel.schema.as_ref().expect("a schema");
        let entry = (
            message.channel.topic.clone(),
            schema.name.clone(),
            String::from_utf8_lossy(&schema.data).to_string(),
        );
        if !channels.contains(&entry) {
            channels.push(entry);
        }
        let json: serde_json::Value =
            serde_json::from_slice(&message.data).expect("a JSON message");
        let serde_json::Value::Object(object) = json else {
            panic!("a message is a JSON object");
        };
        messages.push((message.channel.topic.clone(), message.log_time, object));
    }
    Mcap {
        metadata,
        channels,
        messages,
    }
}

fn without_keys(
    object: &serde_json::Map<String, serde_json::Value>,
    dropped: &[String],
) -> serde_json::Map<String, serde_json::Value> {
    object
        .iter()
        .filter(|(k, _)| !dropped.contains(k))
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect()
}

fn compare_mcap(file: &str, old: &[u8], new: &[u8], dropped: &[String], added: &[String]) {
    let (old, new) = (read_mcap(old), read_mcap(new));
    for (key, value) in &old.metadata {
        let expected = match key.as_str() {
            "spec" => spec_without(value, dropped),
            "command_line" => command_line_without(value, dropped),
            "spec_hash" if added.is_empty() => {
                sha256(spec_without(&old.metadata["spec"], dropped).as_bytes())
            }
            // With added inputs the new spec names them: its hash must be its own.
            "spec_hash" => sha256(new.metadata["spec"].as_bytes()),
            _ => value.clone(),
        };
        let got = match key.as_str() {
            "spec" => new.metadata.get(key).map(|s| spec_without(s, added)),
            "command_line" => new
                .metadata
                .get(key)
                .map(|s| command_line_without(s, added)),
            _ => new.metadata.get(key).cloned(),
        };
        assert_eq!(got, Some(expected), "{file}: metadata {key}");
    }
    assert_eq!(
        old.metadata.len(),
        new.metadata.len(),
        "{file}: metadata keys"
    );
    assert_eq!(old.channels.len(), new.channels.len(), "{file}: channels");
    for (o, n) in old.channels.iter().zip(&new.channels) {
        assert_eq!((&o.0, &o.1), (&n.0, &n.1), "{file}: channel");
        let schema = |text: &str, gone: &[String]| -> serde_json::Value {
            let mut value: serde_json::Value = serde_json::from_str(text).expect("JSON schema");
            if let Some(serde_json::Value::Object(p)) = value.get_mut("properties") {
                *p = without_keys(p, gone);
            }
            value
        };
        let (old_schema, mut new_schema) = (schema(&o.2, dropped), schema(&n.2, added));
        extended_descriptions_as_old(&old_schema, &mut new_schema);
        assert_eq!(old_schema, new_schema, "{file}: schema of {}", o.0);
    }
    assert_eq!(old.messages.len(), new.messages.len(), "{file}: messages");
    for (k, (o, n)) in old.messages.iter().zip(&new.messages).enumerate() {
        assert_eq!(
            (&o.0, o.1),
            (&n.0, n.1),
            "{file}: message {k}'s topic and time"
        );
        assert_eq!(
            without_keys(&o.2, dropped),
            without_keys(&n.2, added),
            "{file}: message {k} differs on the common columns"
        );
    }
}

fn compare_manifest(
    file: &str,
    old: &[u8],
    new: &[u8],
    dropped: &[String],
    added: &[String],
    outputs: &BTreeMap<String, Vec<u8>>,
) {
    let old: BTreeMap<String, serde_json::Value> = serde_json::from_slice(old).expect("JSON");
    let new: BTreeMap<String, serde_json::Value> = serde_json::from_slice(new).expect("JSON");
    let data = outputs
        .get(file.trim_end_matches(".manifest.json"))
        .expect("the manifest's data file");
    let old_spec = old["spec"].as_str().expect("a spec");
    let new_spec = new["spec"].as_str().expect("a spec");
    for (key, value) in &old {
        let expected = match key.as_str() {
            "spec" => serde_json::Value::from(spec_without(old_spec, dropped)),
            "spec_hash" if added.is_empty() => {
                serde_json::Value::from(sha256(spec_without(old_spec, dropped).as_bytes()))
            }
            "spec_hash" => serde_json::Value::from(sha256(new_spec.as_bytes())),
            "sha256" => serde_json::Value::from(sha256(data)),
            "bytes" => serde_json::Value::from(data.len() as u64),
            _ => value.clone(),
        };
        let got = match key.as_str() {
            "spec" => Some(serde_json::Value::from(spec_without(new_spec, added))),
            _ => new.get(key).cloned(),
        };
        assert_eq!(got, Some(expected), "{file}: {key}");
    }
    assert_eq!(old.len(), new.len(), "{file}: keys");
}

#[test]
fn every_golden_command_reproduces_its_recorded_output() {
    let entries = entries();
    assert!(entries.len() >= 30, "{} entries", entries.len());
    for entry in &entries {
        let expected = golden(entry);
        let outputs = run(entry);
        assert_eq!(
            expected.keys().collect::<Vec<_>>(),
            outputs.keys().collect::<Vec<_>>(),
            "{}: the files written",
            entry.name
        );
        for (file, old) in &expected {
            let new = &outputs[file];
            if old == new {
                continue;
            }
            assert!(
                !entry.dropped.is_empty() || !entry.added.is_empty() || entry.superset,
                "{file}: differs from its golden file and the entry declares no column change"
            );
            let text = |b: &[u8]| String::from_utf8(b.to_vec()).expect("UTF-8");
            if entry.superset && file.ends_with(".mcap") {
                compare_mcap_superset(file, old, new);
            } else if entry.superset && file.ends_with(".hypervolume.csv") {
                assert_eq!(text(old), text(new), "{file}: the hypervolume history");
            } else if entry.superset {
                compare_csv_superset(file, &text(old), &text(new));
            } else if file.ends_with(".mcap") {
                compare_mcap(file, old, new, &entry.dropped, &entry.added);
            } else if file.ends_with(".manifest.json") {
                compare_manifest(file, old, new, &entry.dropped, &entry.added, &outputs);
            } else if file.ends_with(".csv") || file.ends_with(".stdout") {
                compare_csv(file, &text(old), &text(new), &entry.dropped, &entry.added);
            } else {
                panic!("{file}: differs from its golden file");
            }
        }
    }
}

#[test]
fn the_comparison_sees_a_changed_cell() {
    // A check of the checker: a table with a column dropped passes, one with a changed cell in a
    // common column does not.
    let old = "a,b,c\n1,2,3\n4,5,6\n";
    compare_csv("t", old, "a,c\n1,3\n4,6\n", &["b".to_string()], &[]);
    let changed = std::panic::catch_unwind(|| {
        compare_csv("t", old, "a,c\n1,3\n4,7\n", &["b".to_string()], &[]);
    });
    assert!(changed.is_err());
    // A column added by the new version is set aside, and the rest still compared.
    let added = ["n".to_string()];
    compare_csv(
        "t",
        old,
        "a,n,c\n1,9,3\n4,9,6\n",
        &["b".to_string()],
        &added,
    );
    let changed = std::panic::catch_unwind(|| {
        compare_csv(
            "t",
            old,
            "a,n,c\n1,9,3\n4,9,7\n",
            &["b".to_string()],
            &added,
        );
    });
    assert!(changed.is_err());
    assert_eq!(
        spec_without(
            "hevis 0.1.0;model=m;a=1;b=lin:0:1:3;design=factorial;columns=a,b,x,status",
            &["b".to_string()]
        ),
        "hevis 0.1.0;model=m;a=1;design=factorial;columns=a,x,status"
    );
    assert_eq!(
        command_line_without("hevis sweep m --a 1 --b-c 2 --d 3", &["b_c".to_string()]),
        "hevis sweep m --a 1 --d 3"
    );
}
