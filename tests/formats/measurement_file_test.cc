#include "apmap/formats/track/measurement_file.h"

#include <gtest/gtest.h>

#include <sstream>

#include "apmap/formats/text/mac_address.h"
#include "apmap/formats/text/text_fields.h"
#include "formats/parse_error_of.h"

namespace apmap::formats {
namespace {

const std::string kHeader = std::string(kMeasurementHeader) + "\n";

std::vector<Measurement> Read(const std::string& text, ParseReport* report = nullptr) {
  std::istringstream in(text);
  return ReadMeasurements(in, "m.csv", report);
}

std::string ErrorOf(const std::string& text) {
  return testing::ParseErrorOf([&] { Read(text); });
}

TEST(MeasurementFile, ReadsAllColumns) {
  ParseReport report;
  const auto m = Read(kHeader +
                          "1574155838.741,04:40:A9:A1:89:C0,JOY CITY,5745,-49,194.5,132.4,0.8,4,"
                          "OPPO PBCM10\n"
                          "1574155838.741,04-40-a9-a1-89-c1,,,-48,194.5,132.4,0,,\n",
                      &report);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].t_s, 1574155838.741);
  EXPECT_EQ(m[0].bssid, "04:40:a9:a1:89:c0");  // upper case normalised
  EXPECT_EQ(m[0].ssid, "JOY CITY");
  EXPECT_EQ(m[0].freq_mhz, 5745.0);
  EXPECT_EQ(m[0].rssi_dbm, -49.0);
  EXPECT_EQ(m[0].x_m, 194.5);
  EXPECT_EQ(m[0].y_m, 132.4);
  EXPECT_EQ(m[0].e_m, 0.8);
  EXPECT_TRUE(m[0].has_floor);
  EXPECT_EQ(m[0].floor, 4);
  EXPECT_EQ(m[0].device, "OPPO PBCM10");
  EXPECT_EQ(m[1].bssid, "04:40:a9:a1:89:c1");  // hyphens normalised
  EXPECT_EQ(m[1].ssid, "");
  EXPECT_EQ(m[1].freq_mhz, 0.0);
  EXPECT_FALSE(m[1].has_floor);
  EXPECT_EQ(m[1].device, "");
  EXPECT_EQ(report.records, 2u);
  EXPECT_EQ(report.lines, 3u);
}

TEST(MeasurementFile, MatchesColumnsByNameAndIgnoresExtraColumns) {
  const auto m = Read(
      " e_m ,rssi_dbm,comment,bssid,y_m,x_m,t_s\n"
      "1.5,-70,\"anything, here\",00:11:22:33:44:55,2,1,10\n");
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].e_m, 1.5);
  EXPECT_EQ(m[0].rssi_dbm, -70.0);
  EXPECT_EQ(m[0].x_m, 1.0);
  EXPECT_EQ(m[0].y_m, 2.0);
  EXPECT_EQ(m[0].t_s, 10.0);
  EXPECT_EQ(m[0].ssid, "");
}

TEST(MeasurementFile, QuotedSsids) {
  const auto m = Read(kHeader +
                      "1,00:11:22:33:44:55,\"Cafe \"\"Zum Hafen\"\", 2nd\",2412,-71,0,0,1,,\n"
                      "2,00:11:22:33:44:55,\" lead\",2412,-71,0,0,1,,\"dev,1\"\n");
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].ssid, "Cafe \"Zum Hafen\", 2nd");
  EXPECT_EQ(m[1].ssid, " lead");
  EXPECT_EQ(m[1].device, "dev,1");
}

TEST(MeasurementFile, HeaderOnlyGivesNoMeasurementsAndBlankLinesAreSkipped) {
  ParseReport report;
  EXPECT_TRUE(Read(kHeader, &report).empty());
  EXPECT_EQ(Read(kHeader + "\n1,00:11:22:33:44:55,,,-50,0,0,1,,\n\n", &report).size(), 1u);
  EXPECT_EQ(report.skipped.at("blank line"), 2u);
}

TEST(MeasurementFile, StreamsTheSameRowsItReads) {
  const std::string text = kHeader +
                           "1,AA:BB:CC:DD:EE:01,x,2412,-50,1,2,0,,p\n"
                           "2,aa:bb:cc:dd:ee:02,,,-60,3,4,0.5,2,\n";
  std::istringstream in(text);
  std::vector<Measurement> streamed;
  ForEachMeasurement(in, "m.csv", nullptr, [&](Measurement&& m) { streamed.push_back(m); });
  const std::vector<Measurement> read = Read(text);
  ASSERT_EQ(streamed.size(), 2u);
  ASSERT_EQ(read.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(streamed[k].bssid, read[k].bssid);
    EXPECT_DOUBLE_EQ(streamed[k].y_m, read[k].y_m);
    EXPECT_EQ(streamed[k].has_floor, read[k].has_floor);
  }
  EXPECT_EQ(streamed[0].bssid, "aa:bb:cc:dd:ee:01");
  EXPECT_EQ(streamed[1].floor, 2);
}

TEST(MeasurementFile, ErrorsNameFileLineAndColumn) {
  const std::string ok = "1,00:11:22:33:44:55,,,-50,0,0,1,,\n";
  EXPECT_EQ(ErrorOf(""),
            "m.csv: empty file (expected the header "
            "'t_s,bssid,ssid,freq_mhz,rssi_dbm,x_m,y_m,e_m,floor,device')");
  EXPECT_EQ(ErrorOf("t_s,bssid,rssi_dbm,x_m,y_m\n"), "m.csv:1: missing column 'e_m' in header");
  EXPECT_EQ(ErrorOf(kHeader + ok + "2,00:11:22:33:44:55,,,abc,0,0,1,,\n"),
            "m.csv:3: rssi_dbm: not a finite number: 'abc'");
  EXPECT_EQ(ErrorOf(kHeader + ok + "2,00:11:22:33:44:55,,,-50,NaN,0,1,,\n"),
            "m.csv:3: x_m: not a finite number: 'NaN'");
  EXPECT_EQ(ErrorOf(kHeader + "2,00:11:22:33:44:55,,,-50,0,0,-0.5,,\n"),
            "m.csv:2: e_m: negative position error '-0.5'");
  EXPECT_EQ(ErrorOf(kHeader + "2,00:11:22:33:44,,,-50,0,0,1,,\n"),
            "m.csv:2: bssid: not a MAC address (xx:xx:xx:xx:xx:xx): '00:11:22:33:44'");
  EXPECT_EQ(ErrorOf(kHeader + "2,00:11:22:33:44:55,a,b,,,-50,0,0,1,,\n"),
            "m.csv:2: expected 10 fields as in the header, found 12 (an unquoted ',' in an SSID?)");
  EXPECT_EQ(ErrorOf(kHeader + "2,00:11:22:33:44:55,,,-50,0,0,1\n"),
            "m.csv:2: expected 10 fields as in the header, found 8");
  EXPECT_EQ(ErrorOf(kHeader + "2,00:11:22:33:44:55,\"open,,,-50,0,0,1,,\n"),
            "m.csv:2: malformed quoting (RFC 4180: a quoted field ends at a lone '\"' before ',')");
  EXPECT_EQ(ErrorOf(kHeader + "2,00:11:22:33:44:55,,2.4GHz,-50,0,0,1,,\n"),
            "m.csv:2: freq_mhz: not a frequency ≥ 0 in MHz: '2.4GHz'");
  EXPECT_EQ(ErrorOf(kHeader + "2,00:11:22:33:44:55,,,-50,0,0,1,1.5,\n"),
            "m.csv:2: floor: not an integer: '1.5'");
}

TEST(MeasurementFile, DuplicateColumnIsAnErrorNotFirstWins) {
  // An extra x_m (e.g. pasted from another file): which one is the position is ambiguous.
  EXPECT_EQ(ErrorOf("t_s,bssid,rssi_dbm,x_m,y_m,e_m,x_m\n1,00:11:22:33:44:55,-50,0,0,1,99\n"),
            "m.csv:1: duplicate column 'x_m' in header (columns 4 and 7): which one holds the "
            "data is ambiguous");
}

TEST(MeasurementFile, WriteThenReadRoundTrips) {
  std::vector<Measurement> in(3);
  in[0] = {1574155838.741, "04:40:a9:a1:89:c0", "JOY CITY", 5745, -49, 194.5, 132.4, 0.8, 4,
           true,           "OPPO PBCM10"};
  in[1] = {1574155838.742, "04:40:a9:a1:89:c1", "", 0, -48, 1.0 / 3.0, -2.5, 0.0, -1, true, ""};
  in[2] = {0.5,    "00:11:22:33:44:55", "a \"quoted\", name ", 2412, -90.5, 0, 0, 12.25, 0, false,
           "dev,1"};
  std::ostringstream out;
  WriteMeasurements(out, in);
  const std::string text = out.str();
  EXPECT_EQ(text.substr(0, text.find('\n', kHeader.size()) + 1),
            kHeader +
                "1574155838.741,04:40:a9:a1:89:c0,JOY CITY,5745,-49,194.5,132.4,0.8,4,"
                "OPPO PBCM10\n");
  EXPECT_NE(text.find(",\"a \"\"quoted\"\", name \",2412,"), std::string::npos);
  const auto back = Read(text);
  ASSERT_EQ(back.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(back[i].t_s, in[i].t_s);
    EXPECT_EQ(back[i].bssid, in[i].bssid);
    EXPECT_EQ(back[i].ssid, in[i].ssid);
    EXPECT_EQ(back[i].freq_mhz, in[i].freq_mhz);
    EXPECT_EQ(back[i].rssi_dbm, in[i].rssi_dbm);
    EXPECT_EQ(back[i].x_m, in[i].x_m);
    EXPECT_EQ(back[i].y_m, in[i].y_m);
    EXPECT_EQ(back[i].e_m, in[i].e_m);
    EXPECT_EQ(back[i].has_floor, in[i].has_floor);
    EXPECT_EQ(back[i].floor, in[i].floor);
    EXPECT_EQ(back[i].device, in[i].device);
  }
}

TEST(MacAddress, Normalises) {
  std::string out;
  EXPECT_TRUE(NormalizeMac("6B:11:4C:D1:29:F2", out));
  EXPECT_EQ(out, "6b:11:4c:d1:29:f2");
  EXPECT_TRUE(NormalizeMac(" 6b-11-4c-d1-29-f2 ", out));
  EXPECT_EQ(out, "6b:11:4c:d1:29:f2");
  EXPECT_FALSE(NormalizeMac("6b:11:4c:d1:29:g2", out));
  EXPECT_FALSE(NormalizeMac("6b:11-4c:d1:29:f2", out));  // mixed separators
  EXPECT_FALSE(NormalizeMac("6b114cd129f2", out));
  EXPECT_FALSE(NormalizeMac("", out));
}

TEST(CsvFields, QuotingRoundTrip) {
  std::vector<std::string_view> fields;
  std::string scratch;
  ASSERT_TRUE(SplitCsvFields("a,\"b,c\",\"\",\"x\"\"y\",", fields, scratch));
  ASSERT_EQ(fields.size(), 5u);
  EXPECT_EQ(fields[0], "a");
  EXPECT_EQ(fields[1], "b,c");
  EXPECT_EQ(fields[2], "");
  EXPECT_EQ(fields[3], "x\"y");
  EXPECT_EQ(fields[4], "");
  EXPECT_FALSE(SplitCsvFields("\"abc", fields, scratch));
  EXPECT_FALSE(SplitCsvFields("\"abc\"d,e", fields, scratch));
  EXPECT_FALSE(SplitCsvFields("ab\"c,e", fields, scratch));
  std::string out;
  AppendCsvField("plain", out);
  out.push_back('|');
  AppendCsvField("has,comma", out);
  out.push_back('|');
  AppendCsvField("line\nbreak", out);
  EXPECT_EQ(out, "plain|\"has,comma\"|\"line break\"");
}

}  // namespace
}  // namespace apmap::formats
