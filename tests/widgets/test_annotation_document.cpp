// The annotation document: every edit is one undo step that undo/redo
// restore exactly, edits autosave at once, a crash's autosave is recovered,
// corrupt or newer sidecars are refused and never written, and undo of an
// edit made on another frame goes to that frame's file. Parameter changes
// share the undo stack.
#include <gtest/gtest.h>

#include "widgets/test_app.h"

#include <QFile>
#include <QSignalSpy>
#include <QUndoStack>
#include <filesystem>
#include <fstream>

#include "common/annotation_document.h"
#include "framework/atomic_file.h"
#include "common/param_model.h"
#include "trunks/trunk_pipeline.h"

using namespace orchard;
using orchard::gui::AnnotationDocument;
using orchard::gui::ParamModel;
using orchard::gui::testing::ensureApp;
namespace fs = std::filesystem;

namespace {

class Annotation : public ::testing::Test {
 protected:
  void SetUp() override {
    ensureApp();
    dir_ = fs::path(::testing::TempDir()) / ("annotation_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  QString frame(const std::string& name) const { return QString::fromStdString((dir_ / (name + ".pcd")).string()); }
  QString sidecar(const std::string& name) const {
    return QString::fromStdString(sidecarPathFor((dir_ / (name + ".pcd")).string()));
  }
  static FrameTruth twoTrunks() {
    FrameTruth t;
    t.frame = "a.pcd";
    t.trunks = {{2.0, 0.5, 0.2, true}, {4.0, -1.0, 0.3, true}};
    return t;
  }
  fs::path dir_;
};

std::string slurp(const QString& p) { return readFile(p.toStdString()); }

}  // namespace

TEST_F(Annotation, EveryEditIsOneUndoStepRestoredExactly) {
  QUndoStack stack;
  AnnotationDocument doc(&stack);
  saveFrameTruth(twoTrunks(), sidecar("a").toStdString());
  ASSERT_TRUE(doc.open(frame("a"), sidecar("a")));
  std::vector<FrameTruth> states{doc.truth()};
  ASSERT_TRUE(doc.addTrunk(6.0, 1.5, 0.25));
  states.push_back(doc.truth());
  ASSERT_TRUE(doc.moveTrunk(0, 2.1, 0.4));
  ASSERT_TRUE(doc.moveTrunk(0, 2.2, 0.3));  // same drag: merges
  states.push_back(doc.truth());
  ASSERT_TRUE(doc.setTrunkDiameter(1, 0.35));
  states.push_back(doc.truth());
  ASSERT_TRUE(doc.deleteTrunk(2));
  states.push_back(doc.truth());
  ASSERT_TRUE(doc.markFalsePositive(3.0, 3.0));
  states.push_back(doc.truth());
  ASSERT_TRUE(doc.acceptDetection(3.0, 3.0, 0.18));  // also removes the rejection mark there
  states.push_back(doc.truth());
  ASSERT_TRUE(doc.setTrunkVisible(0, false));
  states.push_back(doc.truth());

  EXPECT_EQ(stack.count(), static_cast<int>(states.size()) - 1);
  EXPECT_EQ(doc.truth().trunks.size(), 3u);
  EXPECT_TRUE(doc.truth().rejected.empty());
  EXPECT_DOUBLE_EQ(doc.truth().trunks[0].x, 2.2);
  for (int i = static_cast<int>(states.size()) - 2; i >= 0; --i) {
    stack.undo();
    EXPECT_TRUE(doc.truth() == states[static_cast<std::size_t>(i)]) << "after undo to state " << i;
  }
  for (std::size_t i = 1; i < states.size(); ++i) {
    stack.redo();
    EXPECT_TRUE(doc.truth() == states[i]) << "after redo to state " << i;
  }
  EXPECT_FALSE(doc.moveTrunk(7, 0, 0));  // out of range: no step
  EXPECT_EQ(stack.count(), static_cast<int>(states.size()) - 1);
}

TEST_F(Annotation, EditsAutosaveAtOnceAndCommitWritesTheSidecar) {
  QUndoStack stack;
  AnnotationDocument doc(&stack);
  ASSERT_TRUE(doc.open(frame("b"), sidecar("b")));  // no sidecar yet
  EXPECT_FALSE(QFile::exists(doc.autosavePath()));
  ASSERT_TRUE(doc.addTrunk(3.0, 0.0, 0.2));
  ASSERT_TRUE(QFile::exists(doc.autosavePath()));
  EXPECT_TRUE(loadFrameTruth(doc.autosavePath().toStdString()) == doc.truth());
  EXPECT_FALSE(QFile::exists(sidecar("b")));  // not committed yet
  EXPECT_TRUE(doc.dirty());
  ASSERT_TRUE(doc.commit());
  EXPECT_FALSE(QFile::exists(doc.autosavePath()));
  const FrameTruth saved = loadFrameTruth(sidecar("b").toStdString());
  EXPECT_TRUE(saved == doc.truth());
  EXPECT_EQ(saved.frame, "b.pcd");
  // Opening another frame commits the open one.
  ASSERT_TRUE(doc.addTrunk(5.0, 0.0, 0.2));
  ASSERT_TRUE(doc.open(frame("c"), sidecar("c")));
  EXPECT_EQ(loadFrameTruth(sidecar("b").toStdString()).trunks.size(), 2u);
}

// A crash leaves the sidecar as it was and the autosave beside it; opening
// the frame again restores the edits as one undoable step.
TEST_F(Annotation, AutosaveLeftByACrashIsRecovered) {
  saveFrameTruth(twoTrunks(), sidecar("a").toStdString());
  const std::string before = slurp(sidecar("a"));
  std::string autosaved;
  FrameTruth edited;
  {
    QUndoStack stack;
    AnnotationDocument doc(&stack);
    ASSERT_TRUE(doc.open(frame("a"), sidecar("a")));
    doc.addTrunk(7.0, 2.0, 0.4);
    edited = doc.truth();
    autosaved = slurp(doc.autosavePath());
  }  // (the destructor commits; put the files back as a crash would have left them)
  writeFileAtomically(sidecar("a").toStdString(), before);
  writeFileAtomically(AnnotationDocument::autosavePathFor(sidecar("a")).toStdString(), autosaved);

  QUndoStack stack;
  AnnotationDocument doc(&stack);
  QSignalSpy recovered(&doc, &AnnotationDocument::recovered);
  ASSERT_TRUE(doc.open(frame("a"), sidecar("a")));
  EXPECT_EQ(recovered.count(), 1);
  EXPECT_TRUE(doc.truth() == edited);
  stack.undo();
  EXPECT_TRUE(doc.truth() == twoTrunks());
}

TEST_F(Annotation, CorruptOrNewerSidecarIsReadOnlyAndNeverWritten) {
  for (const std::string& text : {std::string("{\"schema_version\": 2, \"trunks\": ["),
                                 std::string(R"({"schema_version": 99, "trunks": []})")}) {
    std::ofstream(sidecar("bad").toStdString(), std::ios::binary) << text;
    QUndoStack stack;
    {
      AnnotationDocument doc(&stack);
      QSignalSpy errors(&doc, &AnnotationDocument::error);
      EXPECT_FALSE(doc.open(frame("bad"), sidecar("bad")));
      EXPECT_TRUE(doc.readOnly());
      EXPECT_TRUE(doc.problem().contains("bad.truth.json")) << doc.problem().toStdString();
      EXPECT_GE(errors.count(), 1);
      EXPECT_FALSE(doc.addTrunk(1, 1, 0.2));
      EXPECT_FALSE(doc.markFalsePositive(1, 1));
      EXPECT_EQ(stack.count(), 0);
      EXPECT_TRUE(doc.commit());
    }
    EXPECT_EQ(slurp(sidecar("bad")), text);
    EXPECT_FALSE(QFile::exists(AnnotationDocument::autosavePathFor(sidecar("bad"))));
  }
}

// History belongs to files, not to whatever frame is open.
TEST_F(Annotation, UndoOfAnEditOnAnotherFrameRewritesThatFrame) {
  QUndoStack stack;
  AnnotationDocument doc(&stack);
  saveFrameTruth(twoTrunks(), sidecar("a").toStdString());
  ASSERT_TRUE(doc.open(frame("a"), sidecar("a")));
  doc.deleteTrunk(0);
  ASSERT_TRUE(doc.open(frame("c"), sidecar("c")));  // commits a (one trunk)
  EXPECT_EQ(loadFrameTruth(sidecar("a").toStdString()).trunks.size(), 1u);
  doc.addTrunk(1, 1, 0.2);
  stack.undo();  // c's edit
  EXPECT_TRUE(doc.truth().trunks.empty());
  stack.undo();  // a's edit, while c is open
  EXPECT_TRUE(loadFrameTruth(sidecar("a").toStdString()) == twoTrunks());
  EXPECT_TRUE(doc.truth().trunks.empty());  // c unchanged
  stack.redo();
  EXPECT_EQ(loadFrameTruth(sidecar("a").toStdString()).trunks.size(), 1u);
}

TEST_F(Annotation, ParameterChangesShareTheUndoStackAndDragsMerge) {
  QUndoStack stack;
  ParamModel model(trunks::trunkPipeline().defaultParams(), "trunks");
  model.setUndoStack(&stack);
  const ParamSet defaults = model.params();
  QSignalSpy changed(&model, &ParamModel::changed);
  model.set("t_o", 300);
  model.set("t_o", 350);  // a slider drag: one step
  model.set("t_p", 0.3);
  EXPECT_EQ(stack.count(), 2);
  model.resetAll();
  EXPECT_EQ(stack.count(), 3);
  EXPECT_DOUBLE_EQ(model.value("t_o"), defaults.value("t_o"));
  stack.undo();
  EXPECT_DOUBLE_EQ(model.value("t_o"), 350);
  EXPECT_DOUBLE_EQ(model.value("t_p"), 0.3);
  stack.undo();
  stack.undo();
  EXPECT_DOUBLE_EQ(model.value("t_o"), defaults.value("t_o"));
  EXPECT_GT(changed.count(), 4);  // every undo/redo notifies, so the pipeline re-runs
  EXPECT_FALSE(model.set("t_o", -5));  // invalid: refused, no step
  EXPECT_EQ(stack.index(), 0);
}
