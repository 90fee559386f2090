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
    fs::remove_dir_all(&root).unwrap();
}
