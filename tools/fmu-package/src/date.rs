//! The `generationDateAndTime` of the model descriptions the packager writes: ISO 8601 in UTC
//! (`2026-12-15T13:30:00Z`), from the clock or, for reproducible builds, from the environment
//! variable `SOURCE_DATE_EPOCH` (seconds since 1970-01-01T00:00:00Z, as the Reproducible
//! Builds project specifies it).
//!
//! Algorithm: the day count since the epoch is turned into a proleptic Gregorian date by
//! the days-to-civil conversion of H. Hinnant ("chrono-compatible low-level date algorithms",
//! 2013): shift the epoch to 0000-03-01 so that leap days fall at the end of a year, split
//! into 400-year eras of 146 097 days, then the year of the era, the day of that year and the
//! month from the five-month cycle `(5·d + 2)/153` of March-based months.

/// Year, month (1–12) and day (1–31) of the day `days` after 1970-01-01 (negative: before).
pub fn civil_from_days(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468; // days since 0000-03-01
    let era = z.div_euclid(146_097);
    let day_of_era = z.rem_euclid(146_097); // 0..=146_096
    let year_of_era = (day_of_era - day_of_era / 1460 + day_of_era / 36_524 - day_of_era / 146_096) / 365; // 0..=399
    let day_of_year = day_of_era - (365 * year_of_era + year_of_era / 4 - year_of_era / 100); // 0..=365, from March 1
    let month_from_march = (5 * day_of_year + 2) / 153; // 0..=11
    let day = (day_of_year - (153 * month_from_march + 2) / 5 + 1) as u32;
    let month = if month_from_march < 10 { month_from_march + 3 } else { month_from_march - 9 } as u32;
    let year = year_of_era + era * 400 + i64::from(month <= 2);
    (year, month, day)
}

/// `YYYY-MM-DDThh:mm:ssZ` of `seconds` since 1970-01-01T00:00:00Z.
pub fn iso8601_utc(seconds: i64) -> String {
    let (days, second_of_day) = (seconds.div_euclid(86_400), seconds.rem_euclid(86_400));
    let (year, month, day) = civil_from_days(days);
    let (h, m, s) = (second_of_day / 3600, second_of_day / 60 % 60, second_of_day % 60);
    format!("{year:04}-{month:02}-{day:02}T{h:02}:{m:02}:{s:02}Z")
}

/// The generation date: `SOURCE_DATE_EPOCH` when it is set, the system clock otherwise.
/// `SOURCE_DATE_EPOCH` must be a non-negative integer of seconds within the years 1970–9999
/// (the range of the four-digit year of `xs:dateTime` used here).
pub fn generation_date_and_time() -> Result<String, String> {
    match std::env::var("SOURCE_DATE_EPOCH") {
        Ok(text) => from_source_date_epoch(&text),
        Err(std::env::VarError::NotPresent) => {
            let now = std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_err(|_| "the system clock is before 1970".to_owned())?;
            Ok(iso8601_utc(now.as_secs() as i64))
        }
        Err(std::env::VarError::NotUnicode(_)) => Err("SOURCE_DATE_EPOCH is not valid UTF-8".into()),
    }
}

/// Last second of 9999-12-31.
const MAX_SECONDS: i64 = 253_402_300_799;

/// The date of a `SOURCE_DATE_EPOCH` value.
pub fn from_source_date_epoch(text: &str) -> Result<String, String> {
    let seconds: i64 = text
        .trim()
        .parse()
        .map_err(|_| format!("SOURCE_DATE_EPOCH = \"{text}\" is not an integer number of seconds since 1970-01-01T00:00:00Z"))?;
    if !(0..=MAX_SECONDS).contains(&seconds) {
        return Err(format!("SOURCE_DATE_EPOCH = {seconds} is outside 1970-01-01 .. 9999-12-31"));
    }
    Ok(iso8601_utc(seconds))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_dates() {
        assert_eq!(iso8601_utc(0), "1970-01-01T00:00:00Z");
        assert_eq!(iso8601_utc(951_782_400), "2000-02-29T00:00:00Z"); // a leap day of a year divisible by 400
        assert_eq!(iso8601_utc(951_868_799), "2000-02-29T23:59:59Z");
        assert_eq!(iso8601_utc(951_955_199), "2000-03-01T23:59:59Z");
        assert_eq!(iso8601_utc(1_234_567_890), "2009-02-13T23:31:30Z");
        assert_eq!(iso8601_utc(2_147_483_647), "2038-01-19T03:14:07Z");
        assert_eq!(iso8601_utc(4_107_542_400), "2100-03-01T00:00:00Z"); // 2100 is not a leap year
        assert_eq!(iso8601_utc(MAX_SECONDS), "9999-12-31T23:59:59Z");
        assert_eq!(iso8601_utc(-1), "1969-12-31T23:59:59Z");
    }

    /// Every day of 1970–2400 against a count that walks the calendar month by month.
    #[test]
    fn every_day_follows_the_calendar() {
        let leap = |y: i64| (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
        let mut days = 0;
        for year in 1970..2400 {
            for month in 1..=12u32 {
                let length = match month {
                    2 if leap(year) => 29,
                    2 => 28,
                    4 | 6 | 9 | 11 => 30,
                    _ => 31,
                };
                for day in 1..=length {
                    assert_eq!(civil_from_days(days), (year, month, day), "day {days}");
                    days += 1;
                }
            }
        }
    }

    #[test]
    fn source_date_epoch_is_checked() {
        assert_eq!(from_source_date_epoch("1700000000").unwrap(), "2023-11-14T22:13:20Z");
        assert!(from_source_date_epoch("yesterday").unwrap_err().contains("not an integer"));
        assert!(from_source_date_epoch("-5").unwrap_err().contains("outside"));
        assert!(from_source_date_epoch("").is_err());
    }
}
