use super::*;

#[test]
fn staged_dir_replaces_whole_or_not_at_all() {
    let root = std::env::temp_dir().join(format!("ashev-staged-{}", std::process::id()));
    let _ = fs::remove_dir_all(&root);
    let target = root.join("result");
    // First result.
    let s = StagedDir::new(&target).unwrap();
    fs::write(s.path().join("a.txt"), "one").unwrap();
    assert!(!target.exists(), "nothing appears before commit");
    s.commit().unwrap();
    assert_eq!(fs::read_to_string(target.join("a.txt")).unwrap(), "one");
    // An abandoned second attempt leaves the first untouched and no staging folder.
    {
        let s = StagedDir::new(&target).unwrap();
        fs::write(s.path().join("a.txt"), "half").unwrap();
    }
    assert_eq!(fs::read_to_string(target.join("a.txt")).unwrap(), "one");
    assert_eq!(fs::read_dir(&root).unwrap().count(), 1);
    // A committed second attempt replaces it whole.
    let s = StagedDir::new(&target).unwrap();
    fs::write(s.path().join("b.txt"), "two").unwrap();
    s.commit().unwrap();
    assert!(!target.join("a.txt").exists());
    assert_eq!(fs::read_to_string(target.join("b.txt")).unwrap(), "two");
    // Nothing left beside it: no staging folder, no previous result moved aside.
    assert_eq!(fs::read_dir(&root).unwrap().count(), 1);
    fs::remove_dir_all(&root).unwrap();
}

/// On Linux the replace is one swap: `exchange` trades two folders' contents by name in one step (the
/// crash-safety of [`StagedDir::commit`] rests on it).
#[cfg(target_os = "linux")]
#[test]
fn exchange_swaps_two_folders() {
    let root = std::env::temp_dir().join(format!("ashev-exchange-{}", std::process::id()));
    let _ = fs::remove_dir_all(&root);
    let (a, b) = (root.join("a"), root.join("b"));
    fs::create_dir_all(&a).unwrap();
    fs::create_dir_all(&b).unwrap();
    fs::write(a.join("f"), "from a").unwrap();
    fs::write(b.join("f"), "from b").unwrap();
    assert!(exchange(&a, &b), "the temporary folder's file system swaps");
    assert_eq!(fs::read_to_string(a.join("f")).unwrap(), "from b");
    assert_eq!(fs::read_to_string(b.join("f")).unwrap(), "from a");
    // A missing folder: nothing is swapped and nothing moves.
    assert!(!exchange(&root.join("missing"), &b));
    assert_eq!(fs::read_to_string(b.join("f")).unwrap(), "from a");
    fs::remove_dir_all(&root).unwrap();
}
